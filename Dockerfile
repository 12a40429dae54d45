# One image for the three services of docker-compose.yml: SUMO (from the eclipse-sumo wheel),
# the policy service (freeway serve) and the bridge (freeway scenario). See docs/service.md.
FROM python:3.11-slim

# numba's cache (the JSON parser, the grid builder) and matplotlib's where any user may write:
# compose runs the containers as the host user (FREEWAY_UID), who has no home here.
ENV PYTHONUNBUFFERED=1 \
    PIP_NO_CACHE_DIR=1 \
    PIP_DISABLE_PIP_VERSION_CHECK=1 \
    NUMBA_CACHE_DIR=/tmp/numba-cache \
    MPLCONFIGDIR=/tmp/matplotlib

WORKDIR /app

# Dependencies first, so that a code change does not reinstall torch (CPU wheels suffice).
COPY pyproject.toml README.md ./
COPY agent/__init__.py agent/__init__.py
RUN pip install --extra-index-url https://download.pytorch.org/whl/cpu . \
    && pip uninstall --yes freeway-ddqn

COPY agent agent
COPY service service
COPY sumo_scenarios sumo_scenarios
# The trained model the service loads (`make train` writes it).
COPY models models
RUN pip install --no-deps .
# numba's cached code compiled now (freeway warm-up), so that the service starts in about a
# second instead of compiling for tens (its health check's budget); any user may add to it.
RUN freeway warm-up && chmod -R a+rwX /tmp/numba-cache

# Not root: none of the three services needs it. /shared is the mount point of the volume SUMO
# and the bridge share (docker-compose.yml); a new volume takes its mode, so any user writes it.
RUN useradd --uid 1000 --create-home freeway && mkdir -p runs && chown freeway runs \
    && mkdir -m 1777 /shared
USER freeway

CMD ["freeway", "--help"]
