# One image for the three services of docker-compose.yml: SUMO (from the eclipse-sumo wheel),
# the policy service (freeway serve) and the bridge (freeway scenario). See docs/service.md.
FROM python:3.11-slim

ENV PYTHONUNBUFFERED=1 \
    PIP_NO_CACHE_DIR=1 \
    PIP_DISABLE_PIP_VERSION_CHECK=1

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

# Not root: none of the three services needs it.
RUN useradd --create-home freeway && mkdir -p runs && chown freeway runs
USER freeway

CMD ["freeway", "--help"]
