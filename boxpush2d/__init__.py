"""boxpush2d."""
