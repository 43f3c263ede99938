"""Pydantic schemas of the REST API (separate from the tables and the domain)."""
