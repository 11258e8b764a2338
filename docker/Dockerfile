# syntax=docker/dockerfile:1
# Camber-line service image. Build from the repository root:
#   docker build -f docker/Dockerfile -t camberline:0.1.0 .

ARG PYTHON_IMAGE=python:3.11.14-slim-trixie

# --- builder: compile the wheels (scikit-fmm ships only an sdist) into a venv ----------------
FROM ${PYTHON_IMAGE} AS builder

# The compilers stay in this stage, which is discarded; pinning Debian versions here would
# only break the build on every point release.
# hadolint ignore=DL3008
RUN apt-get update \
    && apt-get install -y --no-install-recommends gcc g++ \
    && rm -rf /var/lib/apt/lists/*

ENV PIP_NO_CACHE_DIR=1 \
    PIP_DISABLE_PIP_VERSION_CHECK=1 \
    VIRTUAL_ENV=/opt/venv \
    PATH=/opt/venv/bin:$PATH
RUN python -m venv /opt/venv

WORKDIR /src
COPY pyproject.toml README.md ./
COPY core ./core
COPY service ./service
# The runtime needs no installer: drop pip from the venv that is shipped.
RUN pip install . && pip uninstall --yes pip

# --- runtime: the venv only, as an unprivileged user ----------------------------------------
FROM ${PYTHON_IMAGE} AS runtime

# numba caches the core's compiled kernels beside their source unless told otherwise; the
# venv is read-only to the service's user, and so is the root filesystem under compose and
# Kubernetes, which mount a writable /tmp. The fork server compiles them once at start-up
# (about 24 s on a cold cache), before the first worker forks.
ENV PYTHONDONTWRITEBYTECODE=1 \
    PYTHONUNBUFFERED=1 \
    VIRTUAL_ENV=/opt/venv \
    PATH=/opt/venv/bin:$PATH \
    NUMBA_CACHE_DIR=/tmp/numba-cache \
    CAMBER_WORKERS=2 \
    CAMBER_TASK_TIMEOUT_S=10

# A numeric UID lets Kubernetes verify runAsNonRoot.
RUN groupadd --system --gid 10001 camber \
    && useradd --system --uid 10001 --gid camber --no-create-home --shell /usr/sbin/nologin camber

COPY --from=builder /opt/venv /opt/venv

USER 10001:10001
EXPOSE 8000

# The slim image has no curl; the interpreter is there anyway.
HEALTHCHECK --interval=30s --timeout=5s --start-period=20s --retries=3 \
    CMD ["python", "-c", "import urllib.request; urllib.request.urlopen('http://127.0.0.1:8000/healthz', timeout=4)"]

CMD ["camber-service", "--host", "0.0.0.0", "--port", "8000"]
