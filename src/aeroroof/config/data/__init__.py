"""Bundled mission files: ``paper_default.yaml``, the paper's setup."""
