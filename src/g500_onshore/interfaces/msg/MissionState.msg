string name
int32 current_step
time last_active
