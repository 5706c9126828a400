# A classroom server on more than one machine's worth of cores: several crosslink servers
# behind nginx, with sticky sessions. Run from the repository root:
#
#     docker compose -f deploy/compose.yaml up --build
#
# then open http://localhost:8080. Each crosslink server runs its computations in its own
# worker processes (CROSSLINK_WORKERS, default one per core); nginx keeps every browser on
# the server that holds its session (see nginx/crosslink.conf). To add a server, copy a
# service below and add its line to nginx/upstreams.conf. Checked by tests/test_deploy.py:
# this file against the Compose Specification's schema, and the nginx configuration by
# nginx itself, proxying to two real servers.
name: crosslink

# Both servers are the same image (the second build is served from the build cache); the
# image's HEALTHCHECK (/_stcore/health) tells the proxy when they are ready.
x-crosslink: &crosslink
  image: crosslink:latest
  build:
    context: ..
    dockerfile: Dockerfile
  restart: unless-stopped
  environment:
    CROSSLINK_WORKERS: "2"

services:
  crosslink1: *crosslink
  crosslink2: *crosslink
  proxy:
    image: nginx:1.27.5-alpine
    restart: unless-stopped
    ports:
      - "8080:8080"
    volumes:
      - ./nginx/crosslink.conf:/etc/nginx/conf.d/default.conf:ro
      - ./nginx/upstreams.conf:/etc/nginx/crosslink-upstreams.conf:ro
    depends_on:
      crosslink1:
        condition: service_healthy
      crosslink2:
        condition: service_healthy
