Header header
cola2_msgs/GoalDescriptor goal
geometry_msgs/Wrench wrench
cola2_msgs/Bool6Axis disable_axis
