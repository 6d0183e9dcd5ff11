"""Bundled gain sets (ArduPilot parameter files as YAML)."""
