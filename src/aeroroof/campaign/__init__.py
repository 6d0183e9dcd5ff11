"""Campaigns: experiment designs over many simulated flights, run locally or on Ray."""
