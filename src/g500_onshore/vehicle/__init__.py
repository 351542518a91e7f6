"""vehicle layer (see SPEC section 9)."""
