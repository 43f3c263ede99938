"""The HTTP layer: routers, schemas, problem+json errors, dependencies."""
