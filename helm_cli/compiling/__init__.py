"""Compiling: atoms interned to bit positions, ground actions to integer masks, on demand."""
