# syntax=docker/dockerfile:1
# Camber-line service image. Build from the repository root:
#   docker build -f docker/Dockerfile -t camberline:0.1.0 .

ARG PYTHON_IMAGE=python:3.11.14-slim-trixie

# --- builder: compile the wheels (the core's kernels; scikit-fmm ships only an sdist) -------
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
# setup.py builds the kernels (Cython, then gcc): the wheel is built from exactly these files.
COPY pyproject.toml setup.py README.md ./
COPY core ./core
COPY service ./service
# The package's wheel, then the venv from it with the service's dependencies. Every module is
# byte-compiled again (-f: pip's files are checked by the sources' times, which a copy between
# stages need not keep) to files trusted as they are, and the venv made read-only: the service
# writes nothing at start, and nothing at all but to /tmp. The runtime needs no installer: pip
# leaves the venv that is shipped. DL3013 (pin versions): what is installed is the wheel just
# built, and its dependencies' ranges are pyproject.toml's.
# hadolint ignore=DL3013
RUN pip wheel --no-deps --wheel-dir /tmp/wheels . \
    && set -- /tmp/wheels/camberline-*.whl \
    && pip install "$1[service]" \
    && pip uninstall --yes pip \
    && python -m compileall -q -f -j 0 --invalidation-mode unchecked-hash /opt/venv/lib \
    && chmod -R a-w /opt/venv \
    && rm -rf /tmp/wheels

# --- runtime: the venv only, as an unprivileged user ----------------------------------------
FROM ${PYTHON_IMAGE} AS runtime

# No compiler and nothing compiled at run time: the kernels are in the wheel. The root
# filesystem is read-only under compose and Kubernetes, which mount a writable /tmp.
ENV PYTHONDONTWRITEBYTECODE=1 \
    PYTHONUNBUFFERED=1 \
    VIRTUAL_ENV=/opt/venv \
    PATH=/opt/venv/bin:$PATH \
    CAMBER_WORKERS=2 \
    CAMBER_TASK_TIMEOUT_S=10

# A numeric UID lets Kubernetes verify runAsNonRoot.
RUN groupadd --system --gid 10001 camber \
    && useradd --system --uid 10001 --gid camber --no-create-home --shell /usr/sbin/nologin camber

# Owned by root and read-only as built: the service's user can read it, never change it.
COPY --from=builder /opt/venv /opt/venv

USER 10001:10001
EXPOSE 8000

# The service answers within a few seconds of its start (bench/startup.py); the slim image has
# no curl, the interpreter is there anyway.
HEALTHCHECK --interval=30s --timeout=5s --start-period=10s --retries=3 \
    CMD ["python", "-c", "import urllib.request; urllib.request.urlopen('http://127.0.0.1:8000/healthz', timeout=4)"]

CMD ["camber-service", "--host", "0.0.0.0", "--port", "8000"]
