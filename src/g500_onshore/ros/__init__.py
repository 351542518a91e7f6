"""ros layer (see SPEC section 9)."""
