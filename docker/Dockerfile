# Atelier on Debian 12: the same package list as every other machine (scripts/install-deps.sh).
#   docker build -f docker/Dockerfile -t atelier .
#   docker run --rm -v "$PWD/samples:/models" atelier render /models/knot.obj -o /models/knot.png
FROM debian:12
COPY scripts/install-deps.sh /tmp/install-deps.sh
RUN /tmp/install-deps.sh && rm -rf /var/lib/apt/lists/*
WORKDIR /opt/atelier
COPY . .
RUN make build && install -m 0755 build/cli/atelier build/cli/atelier-bin /usr/local/bin/
ENTRYPOINT ["atelier"]
