"""The 3-D scene in a real browser: headless Debian chromium driven by Playwright."""

import io
import os
import shutil
import time

import httpx
import numpy as np
import pytest

CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
FLAGS = ["--headless", "--no-sandbox", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         "--no-first-run"]

pytestmark = pytest.mark.skipif(
    not os.path.exists(CHROMIUM) and not os.environ.get("CI"),
    reason="Debian chromium is not installed here (.ci/run installs it; CI never skips this)")


@pytest.fixture(params=["sqlite"])
def database_url(request, tmp_path):  # one database is enough for the browser
    return f"sqlite:///{tmp_path / 'scene.db'}"


@pytest.fixture
def browser():
    from playwright.sync_api import sync_playwright

    with sync_playwright() as p:
        launched = p.chromium.launch(executable_path=CHROMIUM, args=FLAGS)
        yield launched
        launched.close()


def open_scene(browser, url):
    page = browser.new_page(viewport={"width": 1280, "height": 800})
    errors = []
    page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
    page.on("requestfailed", lambda r: errors.append(f"failed {r.url}"))
    page.goto(url)
    page.get_by_text("take-off mass").wait_for(timeout=60_000)
    return page, errors


def coloured_pixels(png: bytes, rgb: tuple[int, int, int], tolerance: int = 40) -> int:
    from PIL import Image

    image = np.asarray(Image.open(io.BytesIO(png)).convert("RGB")).astype(int)
    return int((np.abs(image - np.array(rgb)).max(axis=2) < tolerance).sum())


def test_scene_shows_the_stored_configuration(live_server, browser):
    configurations = httpx.get(f"{live_server}/api/v1/configurations").json()["items"]
    sprayer = next(c for c in configurations if c["name"].startswith("Spraying X6"))
    page, errors = open_scene(browser, f"{live_server}/viser/configurations/{sprayer['id']}/")
    page.get_by_text(sprayer["name"], exact=True).wait_for(timeout=30_000)
    time.sleep(2)  # let the renderer draw a few frames
    canvas = page.locator("canvas").first.screenshot()
    # The aircraft is there, not a blank canvas: arms and hub (dark), and the translucent
    # propeller discs in the CW (red) and CCW (blue) colours of app/scene/parts.py.
    assert coloured_pixels(canvas, (60, 60, 64), 50) > 200
    assert coloured_pixels(canvas, (245, 190, 185), 30) > 500  # red disc over white
    assert coloured_pixels(canvas, (190, 205, 245), 30) > 500  # blue disc over white
    assert page.get_by_text("42.0 kg").count() >= 1  # take-off mass of section 4.1
    assert errors == []


def test_two_tabs_two_configurations(live_server, browser):
    configurations = httpx.get(f"{live_server}/api/v1/configurations").json()["items"]
    first, second = configurations[0], configurations[2]
    page_a, _ = open_scene(browser, f"{live_server}/viser/configurations/{first['id']}/")
    page_b, _ = open_scene(browser, f"{live_server}/viser/configurations/{second['id']}/")
    page_a.get_by_text(first["name"], exact=True).wait_for(timeout=30_000)
    page_b.get_by_text(second["name"], exact=True).wait_for(timeout=30_000)
    assert page_a.get_by_text(second["name"], exact=True).count() == 0


def test_a_panel_change_reaches_the_metrics(live_server, browser):
    configurations = httpx.get(f"{live_server}/api/v1/configurations").json()["items"]
    sprayer = next(c for c in configurations if c["name"].startswith("Spraying X6"))
    page, errors = open_scene(browser, f"{live_server}/viser/configurations/{sprayer['id']}/")
    page.get_by_text("42.0 kg").first.wait_for(timeout=30_000)
    payload = page.locator("input[type=text]").nth(2)  # the number boxes: Batteries, Tilt, Payload
    start = time.perf_counter()
    payload.fill("20")
    payload.press("Enter")
    page.get_by_text("47.0 kg").first.wait_for(timeout=30_000)  # 5 kg more payload
    print(f"panel change to new metrics in the browser: {1000 * (time.perf_counter() - start):.0f} ms")
    assert errors == []


def test_mission_playback(live_server, browser):
    configurations = httpx.get(f"{live_server}/api/v1/configurations").json()["items"]
    sprayer = next(c for c in configurations if c["name"].startswith("Spraying X6"))
    page, errors = open_scene(browser, f"{live_server}/viser/configurations/{sprayer['id']}/")
    page.get_by_role("button", name="Fly the section 4.1 spraying mission").click()
    page.get_by_text("Completes in 1 sortie").first.wait_for(timeout=90_000)
    time_box = page.locator("input[type=text]").nth(3)  # Batteries, Tilt, Payload, Time s
    assert float(time_box.input_value()) == 0.0
    page.get_by_role("button", name="Play / pause").click()
    page.wait_for_function("el => parseFloat(el.value) > 5", arg=time_box.element_handle(), timeout=30_000)
    page.get_by_role("button", name="Play / pause").click()
    canvas = page.locator("canvas").first.screenshot()
    # the flown track is drawn in power colours (blue to red through purple)
    assert coloured_pixels(canvas, (90, 160, 60), 40) > 20  # the field outline, green
    assert errors == []


def test_offline_mission_page_plays_from_a_file(live_server, browser, tmp_path):
    configurations = httpx.get(f"{live_server}/api/v1/configurations").json()["items"]
    sprayer = next(c for c in configurations if c["name"].startswith("Spraying X6"))
    mission = httpx.post(f"{live_server}/api/v1/configurations/{sprayer['id']}/missions", json={
        "mission": {"route": {"type": "waypoints", "points_m": [[0, 0, 3], [15, 0, 3]], "speed_m_s": 3}}},
        timeout=30).json()
    for _ in range(300):
        if httpx.get(f"{live_server}/api/v1/missions/{mission['id']}").json()["status"] == "done":
            break
        time.sleep(0.2)
    page_file = tmp_path / "mission.html"
    page_file.write_bytes(httpx.get(f"{live_server}/api/v1/missions/{mission['id']}/playback.html",
                                    timeout=60).content)
    page = browser.new_page(viewport={"width": 1280, "height": 800})
    page.goto(page_file.as_uri())  # a file: no server behind it
    page.locator("canvas").first.wait_for(timeout=30_000)
    time.sleep(4)
    canvas = page.locator("canvas").first.screenshot()
    assert coloured_pixels(canvas, (245, 190, 185), 30) + coloured_pixels(canvas, (190, 205, 245), 30) > 200
