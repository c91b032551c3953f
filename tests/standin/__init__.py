"""Test-only stand-in for the coupled solver, and helpers that build run folders for it."""
