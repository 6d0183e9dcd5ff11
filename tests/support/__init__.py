"""Helpers shared by tests (scripted scenarios), not part of the installed package."""
