"""The verification scenes, one module each; harness/registry.py lists them by name."""
