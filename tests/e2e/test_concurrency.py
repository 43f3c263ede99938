"""Parallel writers against the real server: every increment lands, none is lost."""

from concurrent.futures import ThreadPoolExecutor

import httpx

API = "/api/v1"
WRITERS = 4
INCREMENTS = 8


def test_parallel_read_modify_write_loses_no_update(live_server):
    with httpx.Client(base_url=live_server, timeout=30) as http:
        config = http.post(f"{API}/configurations", json={
            "name": "contended", "topology": "X6", "setup": "Setup 4", "battery": "Maxamps 22Ah",
            "payload_kg": 0}).json()
    url = f"{API}/configurations/{config['id']}"

    def writer(_: int) -> int:
        conflicts = 0
        with httpx.Client(base_url=live_server, timeout=30) as http:
            for _ in range(INCREMENTS):
                while True:
                    current = http.get(url).json()
                    response = http.patch(url, json={"version": current["version"],
                                                     "payload_kg": current["payload_kg"] + 1})
                    if response.status_code == 200:
                        break
                    assert response.status_code == 409, response.text
                    conflicts += 1
        return conflicts

    with ThreadPoolExecutor(WRITERS) as pool:
        conflicts = sum(pool.map(writer, range(WRITERS)))
    with httpx.Client(base_url=live_server, timeout=30) as http:
        final = http.get(url).json()
    assert final["payload_kg"] == WRITERS * INCREMENTS
    assert final["version"] == 1 + WRITERS * INCREMENTS
    print(f"{conflicts} stale writes were sent back with 409 and retried")
