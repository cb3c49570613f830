"""omega layer."""
