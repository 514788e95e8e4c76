"""In Chromium: the console's live refresh keeps the keyboard's place and is announced; every badge reads at
4.5:1 at least (WCAG 2.1, 1.4.3); a skip link is the first stop of the keyboard."""

from __future__ import annotations

import httpx
import pytest

from tests.conftest import login

pytestmark = pytest.mark.browser

CONTRAST = """() => {
  const rgb = (s) => s.match(/[\\d.]+/g).slice(0, 3).map(Number);
  const lum = ([r, g, b]) => {
    const f = (c) => { c /= 255; return c <= 0.03928 ? c / 12.92 : Math.pow((c + 0.055) / 1.055, 2.4); };
    return 0.2126 * f(r) + 0.7152 * f(g) + 0.0722 * f(b);
  };
  return [...document.querySelectorAll('.badge')].map((el) => {
    const s = getComputedStyle(el);
    const [a, b] = [lum(rgb(s.color)), lum(rgb(s.backgroundColor))].sort((x, y) => y - x);
    return [el.className, el.textContent.trim(), (a + 0.05) / (b + 0.05)];
  });
}"""


def test_the_owed_refresh_keeps_focus_is_announced_and_badges_read(live_server, browser, match):
    mid, h, url = match["id"], live_server.headers, live_server.url
    httpx.post(f"{url}/api/matches/{mid}/formation", json={"formation": "offensive"}, headers=h)
    decide = {"t": 5, "actor": "h1", "act": "decide-penalty", "args": {"robot": "b3", "violation": "Pushing"}}
    assert httpx.post(f"{url}/api/matches/{mid}/events", json={"events": [decide]}, headers=h).status_code == 201
    context = browser.new_context(viewport={"width": 1280, "height": 900})
    page = context.new_page()
    login(page, url)
    page.goto(f"{url}/matches/{mid}/console?agent=h2")
    page.keyboard.press("Tab")
    assert page.evaluate("document.activeElement.className") == "skip"  # the first stop
    page.keyboard.press("Enter")
    button = page.locator("#owed-now form.act.owed button").first
    button.focus()
    focused = page.evaluate("document.activeElement.id")
    assert focused.startswith("owed-apply-penalty-")
    page.wait_for_function(
        "() => window.htmx !== undefined && document.querySelector('#owed-now').dataset.seen === undefined"
    )
    page.evaluate("document.querySelector('#owed-now').dataset.seen = '1'")  # marks the node before a refresh
    page.wait_for_function("() => document.querySelector('#owed-now').dataset.seen === undefined", timeout=10_000)
    assert page.evaluate("document.activeElement.id") == focused  # the refresh swapped the list; focus stayed
    assert page.get_attribute("#owed-live", "aria-live") == "polite"
    page.goto(f"{url}/matches/{mid}/monitor")
    ratios = page.evaluate(CONTRAST)
    assert ratios and all(r >= 4.5 for _, _, r in ratios), [x for x in ratios if x[2] < 4.5]
    context.close()
