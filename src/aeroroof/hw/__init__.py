"""Companion-computer hardware: the GPIO nailer."""
