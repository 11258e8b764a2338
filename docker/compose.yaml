# Local run of the camber-line service: docker compose -f docker/compose.yaml up --build
name: camberline

services:
  camber:
    build:
      context: ..
      dockerfile: docker/Dockerfile
    image: camberline:0.1.0
    ports:
      - "127.0.0.1:8000:8000"
    environment:
      CAMBER_WORKERS: "2"  # one compute process per CPU of the limit below
      CAMBER_TASK_TIMEOUT_S: "10"
    healthcheck:
      test:
        - CMD
        - python
        - -c
        - import urllib.request; urllib.request.urlopen('http://127.0.0.1:8000/healthz', timeout=4)
      interval: 30s
      timeout: 5s
      # Ready within a few seconds of its start (bench/startup.py): nothing compiles at start.
      start_period: 10s
      retries: 3
    restart: unless-stopped
    init: true
    read_only: true
    tmpfs:
      - /tmp:size=64m,mode=1777
    cap_drop:
      - ALL
    security_opt:
      - no-new-privileges:true
    deploy:
      resources:
        limits:
          cpus: "2"
          memory: 1g
        reservations:
          cpus: "0.5"
          memory: 256m
