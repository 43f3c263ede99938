"""3-D scene of a configuration: trimesh parts built from domain objects, never the database."""
