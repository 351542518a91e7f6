"""gnc layer (see SPEC section 9)."""
