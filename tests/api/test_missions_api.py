"""Missions over REST: queued, run in the background, summary and plot data."""

import time

import pytest

API = "/api/v1"


def stored(client, prefix):
    items = client.get(f"{API}/configurations", params={"per_page": 100}).json()["items"]
    return next(c for c in items if c["name"].startswith(prefix))


def wait(client, mission_id, timeout_s=120):
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        mission = client.get(f"{API}/missions/{mission_id}").json()
        if mission["status"] in ("done", "failed"):
            return mission
        time.sleep(0.2)
    raise AssertionError(f"mission {mission_id} did not finish")


def test_paper_spraying_mission_runs_in_the_background(client):
    x6 = stored(client, "Spraying X6")
    created = client.post(f"{API}/configurations/{x6['id']}/missions", json={"preset": "paper-spraying-x6"})
    assert created.status_code == 202 and created.json()["status"] in ("queued", "running", "done")
    mission = wait(client, created.json()["id"])
    assert mission["status"] == "done" and mission["progress"] == 1.0
    summary = mission["summary"]
    assert summary["completed"] is True and summary["coverage_fraction"] == pytest.approx(1.0)
    # Section 4.1: a 15 L tank at 1.5 L/min empties in 600 s of spraying.
    assert summary["dispersal_time_s"] == pytest.approx(600.0, abs=1.0)
    results = client.get(f"{API}/missions/{mission['id']}/results", params={"points": 200}).json()
    assert results["points"] <= 200
    series = results["series"]
    assert {"time_s", "x_m", "y_m", "z_m", "soc", "power_w", "payload_kg", "throttle"} <= set(series)
    assert series["payload_kg"][0] > series["payload_kg"][-1]
    listed = client.get(f"{API}/configurations/{x6['id']}/missions").json()
    assert [m["id"] for m in listed] == [mission["id"]]


def test_bad_missions_are_refused_before_queueing(client):
    x6 = stored(client, "Spraying X6")
    for body, field in (({"preset": "paper-sowing"}, "preset"), ({}, "mission"),
                        ({"mission": {"route": {"type": "hover", "duration_s": -5}}}, "duration_s")):
        response = client.post(f"{API}/configurations/{x6['id']}/missions", json=body)
        assert response.status_code == 422, response.text
        assert response.json()["errors"][0]["field"].endswith(field)
    assert client.get(f"{API}/configurations/{x6['id']}/missions").json() == []
    assert client.post(f"{API}/configurations/999999/missions",
                       json={"preset": "paper-spraying-x6"}).status_code == 404


def test_results_wait_for_the_mission(client):
    x6 = stored(client, "Spraying X6")
    created = client.post(f"{API}/configurations/{x6['id']}/missions", json={
        "mission": {"route": {"type": "hover", "duration_s": 30}}}).json()
    early = client.get(f"{API}/missions/{created['id']}/results")
    assert early.status_code in (200, 409)
    mission = wait(client, created["id"])
    assert mission["status"] == "done"
    assert client.get(f"{API}/missions/{created['id']}/results").status_code == 200


def test_offline_playback_page(client):
    x6 = stored(client, "Spraying X6")
    created = client.post(f"{API}/configurations/{x6['id']}/missions", json={
        "mission": {"route": {"type": "waypoints", "points_m": [[0, 0, 5], [20, 0, 5], [20, 20, 5]],
                              "speed_m_s": 3}}}).json()
    assert wait(client, created["id"])["status"] == "done"
    page = client.get(f"{API}/missions/{created['id']}/playback.html")
    assert page.status_code == 200 and page.headers["content-type"].startswith("text/html")
    html = page.text
    assert "window.__VISER_EMBED_DATA__=" in html  # the recording is inlined: no server needed
    assert len(html) > 800_000  # with the viewer itself
