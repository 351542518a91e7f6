"""trials layer (see SPEC section 9)."""
