"""Accounts, machine tokens, sessions, and the rights the society gives each role."""
