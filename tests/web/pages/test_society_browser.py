"""In Chromium: the organisation browser's drawings render and its links lead to the tables."""

import pytest

pytestmark = pytest.mark.browser


def test_dependency_graph_and_scene_pattern_render(live_server, page):
    page.goto(f"{live_server.url}/society/dependencies")
    graph = page.locator("svg.graph")
    box = graph.bounding_box()
    assert box and box["width"] > 300 and box["height"] > 200
    assert page.locator("svg.graph g.node").count() == 8
    page.click("nav.subnav >> text=Scenes")
    page.click('#scene-table a:text-is("request-decision")')
    page.wait_for_selector("svg.pattern")
    assert page.locator("svg.pattern g.landmark").count() == 8
    assert "l1 BEFORE (l2 BEFORE l3 AND l4) OR l5 AND l6" in page.locator("#scene-request-decision").inner_text()


def test_switching_rule_set_keeps_the_page(live_server, page):
    page.goto(f"{live_server.url}/society/parameters")
    page.click("nav.subnav .rule-sets >> text=spl-2014")
    assert page.url.endswith("/society/parameters?rule_set=spl-2014")
    assert not page.locator("#parameters").is_visible()  # folded, its summary counting them
    page.click("#parameters-fold summary")
    assert "40 bytes" in page.locator("#parameters").inner_text()
