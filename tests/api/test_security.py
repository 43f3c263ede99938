"""Bearer token for writes, open reads, body size limit, CORS closed by default."""

API = "/api/v1"
BATTERY = {"name": "Secure 12S", "cells": 12, "capacity_ah": 10, "c_rate": 20, "mass_kg": 2.5}


def test_writes_need_the_token_when_one_is_set(make_client):
    client = make_client(api_token="s3cret")
    assert client.get(f"{API}/batteries").status_code == 200
    assert client.post(f"{API}/evaluate", json={"topology": "X4", "setup": "Setup 4",
                                                "battery": "Maxamps 22Ah"}).status_code == 200
    refused = client.post(f"{API}/batteries", json=BATTERY)
    assert refused.status_code == 401
    assert refused.headers["content-type"] == "application/problem+json"
    assert refused.headers["www-authenticate"] == "Bearer"
    wrong = client.post(f"{API}/batteries", json=BATTERY, headers={"Authorization": "Bearer nope"})
    assert wrong.status_code == 401
    assert client.get(f"{API}/batteries", params={"q": "Secure"}).json()["total"] == 0
    allowed = client.post(f"{API}/batteries", json=BATTERY, headers={"Authorization": "Bearer s3cret"})
    assert allowed.status_code == 201
    battery_id = allowed.json()["id"]
    assert client.delete(f"{API}/batteries/{battery_id}").status_code == 401
    assert client.delete(f"{API}/batteries/{battery_id}",
                         headers={"Authorization": "Bearer s3cret"}).status_code == 204


def test_writes_are_open_without_a_token(client):
    assert client.post(f"{API}/batteries", json=BATTERY).status_code == 201


def test_large_bodies_are_refused(make_client):
    client = make_client(max_body_bytes=1000)
    padded = {**BATTERY, "sources": {"mass_kg": "x" * 2000}}
    response = client.post(f"{API}/batteries", json=padded)
    assert response.status_code == 413 and response.json()["status"] == 413
    assert client.get(f"{API}/batteries", params={"q": "Secure"}).json()["total"] == 0


def test_large_streamed_bodies_are_refused(make_client):
    client = make_client(max_body_bytes=1000)

    def chunks():
        yield b'{"name": "x", "sources": {"a": "'
        for _ in range(10):
            yield b"y" * 500
        yield b'"}}'

    response = client.post(f"{API}/batteries", content=chunks(),
                           headers={"content-type": "application/json"})
    assert response.status_code == 413


def test_cors_closed_by_default_and_open_when_configured(make_client):
    closed = make_client()
    response = closed.get(f"{API}/health", headers={"Origin": "https://evil.example"})
    assert "access-control-allow-origin" not in response.headers
    opened = make_client(cors_origins=("https://team.example",))
    response = opened.get(f"{API}/health", headers={"Origin": "https://team.example"})
    assert response.headers["access-control-allow-origin"] == "https://team.example"
