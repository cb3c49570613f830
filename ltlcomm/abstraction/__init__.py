"""abstraction layer."""
