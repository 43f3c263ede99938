from tests.exports.conftest import make_routed_client, routed_client  # noqa: F401
