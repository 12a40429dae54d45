"""A policy whose actions come from the HTTP service (``freeway serve``): ``--service URL``.

A client policy rather than a special case in the bridge: the bridge only needs the
:class:`Policy` protocol, so the same episode code runs with the model in-process or behind
HTTP, and the two give identical episodes (the float32 grids travel as raw bytes). Failures are
retried briefly, then :class:`ServiceError` stops the batch. The client (:class:`Connection`)
is one keep-alive ``http.client`` connection, cut at one deadline per exchange: a decision waits
for one round trip, and httpx's layers cost more than the service itself (docs/benchmarks.md).
"""

import http.client
import io
import socket
import ssl
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from types import TracebackType
from typing import Any
from urllib.parse import parse_qs, quote, urlencode, urlsplit, urlunsplit

import numpy as np
import orjson

from agent.contract import ACTION_NAMES, DrivingConfig
from agent.contract.actions import SUPERVISOR_ACTION_NAMES
from agent.contract.errors import UsageError
from agent.contract.policies import PolicyName
from agent.contract.road import RoadContext
from agent.contract.sensing import SensedScene
from agent.contract.wire import SCENE, SPEC, scene_to_wire, to_wire
from agent.policy.shield import LaneChangeMemory, SupervisorCounts
from agent.policy.tracking import SceneTracker

#: Header the service reads the key from (``service.deps.API_KEY_HEADER``; not imported so that
#: the bridge's workers do not pay for importing FastAPI).
API_KEY_HEADER = "X-API-Key"
#: Environment variable of the key, shared with the service's own setting.
API_KEY_ENV = "FREEWAY_API_KEY"
OCTET_STREAM = "application/octet-stream"
#: Answers worth another try: the service is starting, overloaded or restarting behind a proxy.
RETRY_STATUS = frozenset({429, 502, 503, 504})
#: The most an answer may be, head and body together: the action routes answer a few bytes per
#: grid, so a bigger answer is not the service (or a proxy in front of it has gone astray).
MAX_ANSWER_BYTES = 16 * 1024 * 1024
_OCTETS = {"content-type": OCTET_STREAM}
_JSON = {"content-type": "application/json"}
N_ACTIONS = len(ACTION_NAMES)


class ServiceError(UsageError):
    """The service is unreachable, refused us, or serves another contract.

    A :class:`UsageError` so that every command turns it into a message and exit code 2 (the
    URL, key or model given does not work), never a traceback.
    """


#: What a request can fail with before an answer: refused, reset, timed out, garbled.
TRANSPORT_ERRORS = (OSError, http.client.HTTPException)
#: How a server shows that it closed an idle keep-alive connection (uvicorn: after 5 s): the
#: next request's answer is the end of the stream (``http.client.RemoteDisconnected``, a
#: ``ConnectionResetError``) or its write fails.
_STALE = (ConnectionResetError, BrokenPipeError)


class Connection:
    """One keep-alive HTTP/1.1 connection to ``url`` (``http`` or ``https``), reopened as needed.

    ``http.client`` does the protocol (content-length, chunked, keep-alive or close; TLS with
    the system's trust store; TCP_NODELAY). What it lacks is a bound on the answer as a whole:
    its timeout is per read, so a server that trickles its answer could take ``timeout_s`` per
    byte. The answer is therefore read through :class:`_AnswerReader`, which cuts every read at
    one deadline, ``timeout_s`` after the request began, and refuses an answer over
    :data:`MAX_ANSWER_BYTES` (a :class:`ServiceError`). A request on a connection that the
    server closed while idle is repeated at once on a new one (the action routes are pure
    functions, so repeating is safe); other failures raise :data:`TRANSPORT_ERRORS` and close
    the connection, which the next request opens again.
    """

    def __init__(self, url: str, headers: Mapping[str, str] | None = None, timeout_s: float = 5.0):
        parts = urlsplit(url)
        if parts.scheme not in ("http", "https") or not parts.hostname:
            raise ServiceError(f"the service URL {url!r} is not http://HOST[:PORT]")
        self._url = url
        self._timeout_s = timeout_s
        self._prefix = parts.path.rstrip("/")
        self._headers = dict(headers or {})
        for name, value in self._headers.items():
            _check_header(name, value)
        host, port = parts.hostname, parts.port
        if parts.scheme == "https":
            tls = ssl.create_default_context()
            self._http: http.client.HTTPConnection = http.client.HTTPSConnection(
                host, port, timeout=timeout_s, context=tls
            )
        else:
            self._http = http.client.HTTPConnection(host, port, timeout=timeout_s)
        self._deadline = 0.0
        self._http.response_class = self._response  # type: ignore[assignment]

    @property
    def connected(self) -> bool:
        """Whether a socket is open (kept alive from the last answer)."""
        return self._http.sock is not None

    def request(
        self,
        method: str,
        path: str,
        body: bytes | None = None,
        headers: Mapping[str, str] | None = None,
    ) -> tuple[int, bytes]:
        """``(status, body)`` of one exchange."""
        for attempt in (0, 1):
            reused = self.connected
            try:
                return self._exchange(method, self._prefix + path, body, headers or {})
            except _STALE:
                self.close()
                if not reused or attempt:
                    raise
            except BaseException:
                self.close()  # a half-done exchange leaves the connection unusable
                raise
        raise AssertionError("unreachable")

    def _exchange(
        self, method: str, path: str, body: bytes | None, headers: Mapping[str, str]
    ) -> tuple[int, bytes]:
        """One request and its whole answer within ``timeout_s``."""
        self._deadline = time.perf_counter() + self._timeout_s
        if self._http.sock is not None:
            self._http.sock.settimeout(self._timeout_s)
        self._http.request(method, path, body, {**self._headers, **headers})
        with self._http.getresponse() as answer:
            return answer.status, answer.read()

    def _response(self, sock: socket.socket, **kwargs: Any) -> http.client.HTTPResponse:
        """``http.client``'s answer, read through a deadline (its ``response_class``)."""
        reader = _AnswerReader(sock, self._deadline, self._url, self._timeout_s)
        return http.client.HTTPResponse(reader, **kwargs)  # type: ignore[arg-type]

    def close(self) -> None:
        self._http.close()


class _AnswerReader(io.RawIOBase):
    """The socket as ``http.client`` reads an answer from it (it asks for ``makefile``): each
    read waits at most until ``deadline``, and all of them together bring at most
    :data:`MAX_ANSWER_BYTES`, head and body."""

    def __init__(self, sock: socket.socket, deadline: float, url: str, timeout_s: float):
        super().__init__()
        self._sock, self._deadline, self._url, self._timeout_s = sock, deadline, url, timeout_s
        # the socket's own raw reader: it counts as a user of the socket, so that
        # http.client's closing of a connection that ends with this answer waits for it
        self._raw = sock.makefile("rb", buffering=0)
        self._size = 0

    def makefile(self, mode: str) -> io.BufferedReader:
        return io.BufferedReader(self, 65536)

    def readable(self) -> bool:
        return True

    def readinto(self, buffer: Any) -> int:
        left_s = self._deadline - time.perf_counter()
        try:
            if left_s <= 0:
                raise TimeoutError
            self._sock.settimeout(left_s)
            n = self._raw.readinto(buffer) or 0
        except TimeoutError:  # each wait is cut at the deadline, so this is the deadline
            raise TimeoutError(f"no complete answer within {self._timeout_s:g} s") from None
        self._size += n
        if self._size > MAX_ANSWER_BYTES:
            raise ServiceError(
                f"the service at {self._url} answered more than "
                f"{MAX_ANSWER_BYTES / 2**20:g} MiB: not the freeway service"
            )
        return n

    def close(self) -> None:
        self._raw.close()
        super().close()


def _check_header(name: str, value: str) -> None:
    """A CR or LF in a value (an API key from the environment, say) would smuggle in headers of
    its own: refused, as is what HTTP cannot carry, before any connection is made."""
    line = f"{name}: {value}"
    if any(c in line for c in "\r\n\0") or not name.isascii() or not line.isprintable():
        raise ServiceError(f"the header {name!r} has a line break or another control in it")
    try:
        line.encode("latin-1")
    except UnicodeEncodeError:
        raise ServiceError(f"the header {name!r} is not latin-1 text") from None


@dataclass(frozen=True)
class ServiceInfo:
    """What ``GET /v1/model?model=NAME`` says is served; kept for provenance (summary, logs)."""

    url: str
    checksum: str
    git_commit: str | None
    provenance: dict[str, Any]
    #: The name the service serves the model under (None: a service without names).
    name: str | None = None

    def as_dict(self) -> dict[str, Any]:
        return {
            "url": self.url,
            "model": self.name,
            "model_checksum": self.checksum,
            "git_commit": self.git_commit,
        }


#: The query keys a service URL may carry for :class:`ServicePolicy`.
_URL_KEYS = ("model", "sha256")


def service_url(url: str, model: str | None = None, checksum: str | None = None) -> str:
    """``url`` naming the model to ask for (``?model=NAME``) and the weights it must have
    (``&sha256=HEX``): how a batch hands its checked choice to every worker's ServicePolicy."""
    base, _, _ = split_service_url(url)
    query = urlencode({k: v for k, v in (("model", model), ("sha256", checksum)) if v})
    return f"{base}?{query}" if query else base


def split_service_url(url: str) -> tuple[str, str | None, str | None]:
    """``(base URL, model, sha256)`` of a service URL that may carry ``?model=&sha256=``."""
    parts = urlsplit(url)
    query = parse_qs(parts.query, keep_blank_values=True)
    unknown = sorted(set(query) - set(_URL_KEYS))
    if unknown or any(len(v) > 1 for v in query.values()):
        raise ServiceError(
            f"the service URL {url!r} may carry only ?model=NAME and &sha256=HEX, once each"
        )
    base = urlunsplit((parts.scheme, parts.netloc, parts.path, "", "")).rstrip("/")
    model, checksum = ((query.get(k) or [None])[0] or None for k in _URL_KEYS)
    return base, model, checksum


class ServicePolicy:
    """A Policy over ``POST /v1/act/batch?model=NAME`` on one keep-alive connection.

    The model is chosen once, when the policy is made, and named on every request, so that a
    service that serves several models answers with the same one throughout: ``model`` by name,
    else the one whose weights have ``checksum`` (``GET /v1/models``), else the service's
    default; with ``checksum`` a model of other weights is refused, naming both checksums.

    :param url: base URL of the service, e.g. ``http://127.0.0.1:8000``; it may carry
        ``?model=NAME&sha256=HEX`` instead of the two arguments (:func:`service_url`: how a
        batch's workers get them).
    :param api_key: sent as ``X-API-Key`` (the service's ``FREEWAY_API_KEY``), if any.
    :param timeout_s: per request; a batch of one grid takes well under a millisecond.
    :param retries: further tries after a failed request, ``backoff_s * 2**i`` apart.
    :param binary: float32 bytes (exact, fastest) instead of JSON numbers.
    :param model: the served model's name (``freeway``, ``sumo``, ...).
    :param checksum: the weights' sha256 the model must have.
    :param source: where ``checksum`` comes from, for the messages (``models/sumo/model.pt``).
    """

    def __init__(
        self,
        url: str,
        api_key: str | None = None,
        timeout_s: float = 5.0,
        retries: int = 3,
        backoff_s: float = 0.2,
        name: str = PolicyName.RL,
        binary: bool = True,
        sleep: Callable[[float], None] = time.sleep,
        model: str | None = None,
        checksum: str | None = None,
        source: str | None = None,
    ):
        self.name = name
        #: ``rl-shield``'s counts, from the service's answers.
        self.counts = SupervisorCounts()
        #: The supervisor's one piece of state, kept here and sent with each request (how long
        #: a lane change counts is the service's setting).
        self.lane_changes = LaneChangeMemory()
        #: The scene's tracker, the other state in-process rl-shield keeps for its plan: the
        #: service keeps none, so each scene goes with its fronts' tracked bounds.
        self.scenes = SceneTracker(DrivingConfig().step_s)
        base, url_model, url_checksum = split_service_url(url)
        self.url = base
        self.model, self.checksum = model or url_model, checksum or url_checksum
        self.source = source
        self.retries, self.backoff_s, self.binary = retries, backoff_s, binary
        self._sleep = sleep
        headers = {API_KEY_HEADER: api_key} if api_key else {}
        self._connection = Connection(self.url, headers, timeout_s)
        try:
            self.info = self._check_model()
        except BaseException:
            self.close()
            raise
        self._query = f"?model={quote(self.info.name, safe='')}" if self.info.name else ""

    @property
    def reads_road(self) -> bool:
        """``rl-shield`` asks the service's supervisor (``?shield=true``), which needs the road."""
        return self.name == PolicyName.RL_SHIELD

    @property
    def reads_scene(self) -> bool:
        """``rl-shield`` sends the list sensor's scene where the env has one (our simulator's),
        for the service's supervisor to plan the lane ahead over, as in-process."""
        return self.reads_road

    # -- the Policy protocol -------------------------------------------------------------------
    def act(
        self,
        grids: np.ndarray,
        context: RoadContext | None = None,
        scene: SensedScene | None = None,
    ) -> np.ndarray:
        """Actions (N,) for grids (N, 525), as the service's model chooses them (``rl-shield``:
        its supervisor, told ``context`` and each grid's ``scene``, one request per distinct
        road and scene)."""
        grids = np.asarray(grids, dtype=np.float32).reshape(len(grids), -1)
        if not self.reads_road:
            return self._act(grids, self._query)
        road = context or RoadContext.open_road(len(grids))
        road = self.lane_changes.context(road, len(grids))
        if scene is not None:
            scene = self.scenes.narrow(scene, road.position_error, road.others_keep_speed)
        sep = "&" if self._query else "?"
        scenes = [
            {} if scene is None else {SCENE: scene_to_wire(scene, i)} for i in range(len(grids))
        ]
        queries = [
            self._query + sep + urlencode({"shield": "true", **to_wire(road, i), **scenes[i]})
            for i in range(len(grids))
        ]
        actions = np.empty(len(grids), dtype=np.int64)
        proposed, emergency = actions.copy(), np.zeros(len(grids), dtype=bool)
        for query in dict.fromkeys(queries):
            rows = np.array([q == query for q in queries])
            actions[rows], proposed[rows], emergency[rows] = self._act(grids[rows], query, True)
        self.counts.add(actions, proposed, emergency)
        self.lane_changes.add(actions)
        return actions

    def start(self, slots: np.ndarray, info: dict) -> None:
        """A new episode in each of ``slots``: the supervisor's counts start afresh."""
        self.counts.start(slots)
        self.lane_changes.start(slots)
        self.scenes.start(slots)

    def finish(self, slot: int) -> dict[str, int]:
        """The supervisor's counts of the episode that just ended in ``slot`` (``rl-shield``)."""
        return self.counts.finish(slot) if self.reads_road else {}

    def _act(self, grids: np.ndarray, query: str, shielded: bool = False) -> Any:
        """The answer's actions; ``shielded``: and the network's proposals and which decisions
        found no safe high-level action."""
        if self.binary:
            body = np.ascontiguousarray(grids, dtype="<f4").tobytes()
            headers = _OCTETS
        else:
            body = orjson.dumps({"grids": grids}, option=orjson.OPT_SERIALIZE_NUMPY)
            headers = _JSON
        answer = self._request("POST", f"/v1/act/batch{query}", body, headers)
        actions = answer.get("actions")
        # type() is int, as isinstance() would take true and false (1.0 is not an action either).
        if not isinstance(actions, list) or not all(type(a) is int for a in actions):
            raise ServiceError(
                f"the service at {self.url} answered actions that are not a list of integers: "
                f"{orjson.dumps(actions)[:100].decode('utf-8', 'replace')}"
            )
        n_actions = len(SUPERVISOR_ACTION_NAMES) if self.reads_road else N_ACTIONS  # + brakes
        if len(actions) != len(grids) or not all(0 <= a < n_actions for a in actions):
            raise ServiceError(
                f"the service at {self.url} answered {len(actions)} actions for {len(grids)} "
                f"grids (or an action outside 0..{n_actions - 1})"
            )
        if not shielded:
            return np.array(actions, dtype=np.int64)
        proposed, emergency = answer.get("proposed"), answer.get("emergency")
        if not (
            isinstance(proposed, list)
            and isinstance(emergency, list)
            and len(proposed) == len(emergency) == len(grids)
        ):
            raise ServiceError(
                f"the service at {self.url} answered a shielded batch without one proposal and "
                "one emergency flag per grid: is it older than the shield?"
            )
        return np.array(actions), np.array(proposed), np.array(emergency, dtype=bool)

    def provenance(self) -> dict[str, str]:
        """The weights the service acts with: its URL and the checksum it reports."""
        model = f"{self.url}/v1/model{self._query}"
        return {"model": model, "model_sha256": self.info.checksum or "none"}

    def probe(self) -> ServiceInfo:
        """One action on an empty road: fails now, not mid-batch, on a wrong or missing key."""
        self.act(np.zeros((1, SPEC.size), dtype=np.float32))
        return self.info

    # -- plumbing ------------------------------------------------------------------------------
    def _check_model(self) -> ServiceInfo:
        """The service must speak our contract (same grid shape, same actions in the same order)
        and serve the model asked for, with the weights asked for."""
        name = self.model if self.model is not None else self._find_by_checksum()
        query = f"?model={quote(name, safe='')}" if name else ""
        meta = self._request("GET", f"/v1/model{query}")
        shape = tuple(meta.get("grid", {}).get("shape", ()))
        if shape != SPEC.shape:
            raise ServiceError(f"the service at {self.url} expects grids {shape}, not {SPEC.shape}")
        actions = tuple(meta.get("actions", ()))
        if actions != tuple(ACTION_NAMES):
            raise ServiceError(
                f"the service at {self.url} has actions {list(actions)}, not {list(ACTION_NAMES)}"
            )
        served = str(meta.get("checksum", ""))
        served_name = meta.get("name") if isinstance(meta.get("name"), str) else name
        if self.checksum is not None and served != self.checksum:
            raise ServiceError(
                f"the service at {self.url} serves model {served_name or '(default)'} with weights "
                f"sha256 {served or 'unknown'}, not {self.checksum}{self._from()}; start the "
                "service with that model (freeway serve --model PATH) or ask for the one it has"
            )
        return ServiceInfo(
            url=self.url,
            checksum=served,
            git_commit=meta.get("git_commit"),
            provenance=dict(meta.get("provenance") or {}),
            name=served_name,
        )

    def _from(self) -> str:
        return f" (what {self.source} holds)" if self.source else ""

    def _find_by_checksum(self) -> str | None:
        """The name of the served model with ``checksum`` (the default first); without a
        checksum, None: the service's default."""
        if self.checksum is None:
            return None
        listing = self._request("GET", "/v1/models")
        models = [m for m in listing.get("models") or [] if isinstance(m, dict)]
        default = listing.get("default")
        matches = sorted(
            (m.get("name") != default, str(m.get("name")))
            for m in models
            if m.get("checksum") == self.checksum
        )
        if matches:
            return matches[0][1]
        served = ", ".join(f"{m.get('name')} (sha256 {m.get('checksum')})" for m in models)
        raise ServiceError(
            f"the service at {self.url} serves no model with weights sha256 {self.checksum}"
            f"{self._from()}; it serves {served or 'none'}"
        )

    def _request(
        self,
        method: str,
        path: str,
        body: bytes | None = None,
        headers: Mapping[str, str] | None = None,
    ) -> dict[str, Any]:
        """One request, retried on connection problems and 429/5xx; a JSON object back."""
        problem = ""
        for attempt in range(self.retries + 1):
            if attempt:
                self._sleep(self.backoff_s * 2 ** (attempt - 1))
            try:
                status, content = self._connection.request(method, path, body, headers)
            except TRANSPORT_ERRORS as exc:
                problem = f"{type(exc).__name__}: {exc}" if str(exc) else type(exc).__name__
                continue
            if status in RETRY_STATUS or status >= 500:
                problem = _describe(status, content)
                continue
            if status >= 400:  # 4xx: our request or key is wrong; another try won't help
                raise ServiceError(
                    f"the service at {self.url} refused {path}: {_describe(status, content)}"
                )
            try:
                document = orjson.loads(content)
            except orjson.JSONDecodeError:
                document = None
            if not isinstance(document, dict):
                raise ServiceError(f"the service at {self.url} answered {path} with non-JSON")
            return document
        tries = self.retries + 1
        raise ServiceError(
            f"the service at {self.url} did not answer {path} after {tries} "
            f"{'try' if tries == 1 else 'tries'} ({problem})"
        )

    def close(self) -> None:
        self._connection.close()

    def __enter__(self) -> "ServicePolicy":
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close()


def _describe(status: int, content: bytes) -> str:
    """``HTTP 401: missing or wrong X-API-Key header`` from the service's ``detail``."""
    try:
        detail = orjson.loads(content).get("detail", "")
    except (orjson.JSONDecodeError, AttributeError):
        detail = content[:200].decode("utf-8", "replace")
    return f"HTTP {status}" + (f": {detail}" if detail else "")


def check_service(
    url: str,
    api_key: str | None = None,
    model: str | None = None,
    checksum: str | None = None,
    source: str | None = None,
) -> ServiceInfo:
    """Fail fast, before SUMO starts: the service answers, speaks our contract, serves the
    model asked for (by name or by its weights' checksum, see :class:`ServicePolicy`) and
    takes the key."""
    with ServicePolicy(url, api_key=api_key, model=model, checksum=checksum, source=source) as p:
        return p.probe()
