"""Shared fixtures: the seed catalogue and a configuration builder."""

from __future__ import annotations

import pytest
from hypothesis import settings

from app.catalogue import ConfigurationSpec, build_configuration, load_catalogue

settings.register_profile("heavylift", max_examples=60, deadline=None)
settings.load_profile("heavylift")


@pytest.fixture(scope="session")
def catalogue():
    return load_catalogue()


@pytest.fixture(scope="session")
def configure(catalogue):
    """configure(**fields) -> physics Configuration from ConfigurationSpec fields."""

    def build(**fields):
        return build_configuration(ConfigurationSpec.from_mapping(fields), catalogue)

    return build
