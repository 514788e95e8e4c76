"""JSON API under /api, one module per entity."""

from fastapi import APIRouter

from webapp.web.api import agents, contracts, events, health, matches, poses, society, state

router = APIRouter(prefix="/api")
for module in (health, matches, agents, contracts, events, poses, society, state):
    router.include_router(module.router)
