"""Persistence: SQLAlchemy tables, Alembic glue, seeding and repository functions."""
