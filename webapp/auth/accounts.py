"""Users (argon2 password hashes), machine tokens (stored as hashes, revocable), sessions, agent links."""

from __future__ import annotations

import hashlib
import secrets
from dataclasses import dataclass, field
from datetime import UTC, datetime

from pwdlib import PasswordHash
from sqlalchemy import and_, bindparam
from sqlmodel import Session, col, select

from webapp.errors import InputError
from webapp.models import AgentLink, ApiToken, AppSecret, User, UserSession, utcnow

_hasher = PasswordHash.recommended()  # argon2id


def digest(secret: str) -> str:
    # Tokens and session keys are 256-bit random values: a plain hash keeps them unusable if the store leaks.
    return hashlib.sha256(secret.encode()).hexdigest()


def add_user(session: Session, name: str, password: str, admin: bool = False) -> User:
    if not name or len(name) > 80 or not name.isprintable():
        raise InputError.at(["name"], "a user name is 1 to 80 printable characters")
    if len(password) < 8:
        raise InputError.at(["password"], "a password has at least 8 characters")
    if session.exec(select(User).where(User.name == name)).first():
        raise InputError.at(["name"], f"user {name} exists already", "duplicate")
    user = User(name=name, password_hash=_hasher.hash(password), is_admin=admin)
    session.add(user)
    session.commit()
    session.refresh(user)
    return user


_UNKNOWN = _hasher.hash(secrets.token_urlsafe(16))  # verified against for unknown names: the same time either way


def user_named(session: Session, name: str) -> User | None:
    return session.exec(select(User).where(User.name == name)).first()


def password_hash_of(session: Session, name: str) -> str | None:
    user = user_named(session, name)
    return user.password_hash if user is not None else None


def verify_password(password: str, stored: str | None) -> bool:
    """The slow part of a login (argon2): pure, so it runs in a worker thread."""
    ok = _hasher.verify(password, stored or _UNKNOWN)
    return ok and stored is not None


def create_token(
    session: Session, name: str, user: User | None = None, match_id: int | None = None, agent: str | None = None
) -> str:
    token = "tl_" + secrets.token_urlsafe(32)
    session.add(
        ApiToken(name=name, token_hash=digest(token), user_id=user.id if user else None, match_id=match_id, agent=agent)
    )
    session.commit()
    return token


def revoke_token(session: Session, name: str) -> int:
    rows = session.exec(select(ApiToken).where(ApiToken.name == name, ApiToken.revoked_at == None)).all()  # noqa: E711
    for row in rows:
        row.revoked_at = utcnow()
        session.add(row)
    session.commit()
    return len(rows)


def link_agent(session: Session, user_name: str, match_id: int, agent: str) -> AgentLink:
    user = session.exec(select(User).where(User.name == user_name)).first()
    if user is None:
        raise InputError.at(["body", "user"], f"unknown user '{user_name}'", "unknown_user")
    existing = session.exec(
        select(AgentLink).where(AgentLink.user_id == user.id, AgentLink.match_id == match_id)
    ).first()
    if existing:
        session.delete(existing)
        session.flush()
    link = AgentLink(user_id=user.id, match_id=match_id, agent=agent)
    session.add(link)
    session.commit()
    session.refresh(link)
    return link


def user_names(session: Session) -> list[str]:
    """Every account's name, in order: whom an admin may link to an agent."""
    return list(session.exec(select(User.name).order_by(User.name)).all())


def links_of(session: Session, match_id: int) -> dict[str, str]:
    """Each agent of the match linked to an account, with that account's name."""
    rows = session.exec(
        select(AgentLink.agent, User.name)
        .join(User, col(User.id) == col(AgentLink.user_id))
        .where(AgentLink.match_id == match_id)
    ).all()
    return dict(rows)


def start_session(session: Session, user: User) -> tuple[str, str]:
    """A new session (never a reused one: the key changes at every login). Answers the key and CSRF token."""
    key = secrets.token_urlsafe(32)
    csrf = secrets.token_urlsafe(24)
    session.add(UserSession(key_hash=digest(key), user_id=user.id, csrf_token=csrf))
    session.commit()
    return key, csrf


def end_session(session: Session, key: str) -> None:
    row = session.exec(select(UserSession).where(UserSession.key_hash == digest(key))).first()
    if row and row.ended_at is None:
        row.ended_at = utcnow()
        session.add(row)
        session.commit()


def secret_key(session: Session, configured: str | None) -> str:
    if configured:
        return configured
    row = session.exec(select(AppSecret)).first()
    if row is None:
        row = AppSecret(value=secrets.token_urlsafe(48))
        session.add(row)
        session.commit()
    return row.value


@dataclass
class Principal:
    """Who is asking: a logged-in user (session), a machine (token), or nobody."""

    user: User | None = None
    token: ApiToken | None = None
    csrf_token: str | None = None
    via: str = "anonymous"  # session | token | field (the UDP listeners) | anonymous
    links: dict[int, str] = field(default_factory=dict)  # match id -> agent key

    @property
    def authenticated(self) -> bool:
        return self.via != "anonymous"

    @property
    def identity(self) -> str:
        """Who the caller is, for scoping what it stores (idempotency keys): a token, else its user."""
        if self.token is not None:
            return f"token {self.token.id}"
        return f"user {self.user.id}" if self.user is not None else "anonymous"

    @property
    def is_admin(self) -> bool:
        return bool(self.user and self.user.is_admin and (self.token is None or self.token.agent is None))

    @property
    def name(self) -> str:
        if self.user:
            return self.user.name
        if self.token:
            return self.token.name
        return "the field network" if self.via == "field" else "anonymous"

    def agent_in(self, match_id: int) -> str | None:
        if self.token is not None and self.token.agent is not None:
            return self.token.agent if self.token.match_id == match_id else None
        return self.links.get(match_id)


# One query for the token, its user and the user's links, written once (a machine sends a batch every few
# milliseconds). A token bound to an agent acts as that agent only, so the user's links are not joined for it.
_TOKEN_QUERY = (
    select(ApiToken, User, AgentLink.match_id, AgentLink.agent)
    .join(User, col(User.id) == col(ApiToken.user_id), isouter=True)
    .join(AgentLink, and_(col(AgentLink.user_id) == col(User.id), col(ApiToken.agent).is_(None)), isouter=True)
    .where(col(ApiToken.token_hash) == bindparam("token_hash"))
)


def principal_from_token(session: Session, token: str) -> Principal | None:
    found = session.exec(_TOKEN_QUERY, params={"token_hash": digest(token)}).all()
    if not found or found[0][0].revoked_at is not None:
        return None
    row, user = found[0][0], found[0][1]
    links = {match_id: agent for _, _, match_id, agent in found if match_id is not None}
    return Principal(user=user, token=row, via="token", links=links)


def principal_from_session(
    session: Session, key: str, idle_seconds: float = 12 * 3600, max_seconds: float = 7 * 86400, touch: bool = True
) -> Principal | None:
    """The principal of a live session; an idle or too old one is ended here and answers None. `touch`: the
    asking counts as the session's use (a request does; a check that an open viewer may stay open does not)."""
    row = session.exec(select(UserSession).where(UserSession.key_hash == digest(key))).first()
    if row is None or row.ended_at is not None:
        return None
    now = utcnow()
    created = _aware(row.created_at)
    seen = _aware(row.last_seen_at) if row.last_seen_at is not None else created
    if (now - created).total_seconds() > max_seconds or (now - seen).total_seconds() > idle_seconds:
        row.ended_at = now
        session.add(row)
        session.commit()
        return None
    if touch and (now - seen).total_seconds() > 60:
        row.last_seen_at = now
        session.add(row)
        session.commit()
    user = session.get(User, row.user_id)
    if user is None:
        return None
    return Principal(user=user, csrf_token=row.csrf_token, via="session", links=_links(session, user))


def _aware(when: datetime) -> datetime:
    return when if when.tzinfo else when.replace(tzinfo=UTC)


def _links(session: Session, user: User | None) -> dict[int, str]:
    if user is None:
        return {}
    return {
        link.match_id: link.agent for link in session.exec(select(AgentLink).where(AgentLink.user_id == user.id)).all()
    }
