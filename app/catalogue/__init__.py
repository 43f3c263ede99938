"""The seed catalogue of data/ as domain objects, without a database."""

from app.catalogue.loader import Catalogue, load_catalogue
from app.catalogue.spec import ConfigurationSpec, build_configuration

__all__ = ["Catalogue", "ConfigurationSpec", "build_configuration", "load_catalogue"]
