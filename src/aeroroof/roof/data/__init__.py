"""Bundled roof files (``aeroroof roof plan --builtin NAME``)."""
