# Atelier's container image, two stages on Debian 12. The package lists are
# scripts/install-deps.sh's (the full list to build and test; `runtime` for the image).
#   docker build -f docker/Dockerfile -t atelier .                       (about 310 MB)
#   docker build -f docker/Dockerfile --build-arg WITH_VIDEO=1 -t atelier:video .
#                                               (+ FFmpeg's libraries for MP4/GIF turntables)
#   docker run --rm -p 8080:8080 -v "$PWD/samples:/models:ro" atelier
#   docker run --rm -v "$PWD/samples:/models" atelier render /models/knot.obj -o /models/knot.png
# No container engine runs on the project's machines: `make test-image` builds the runtime
# stage's package set in a debootstrap root and runs the binary there (docs/DEPLOY.md).

FROM debian:12 AS build
COPY scripts/install-deps.sh /tmp/install-deps.sh
RUN /tmp/install-deps.sh && rm -rf /var/lib/apt/lists/*
WORKDIR /src
COPY . .
# Build, then the tests that need no browser, network or root: unit, server, GL (llvmpipe),
# CLI, HTTP and the fleet behind HAProxy.
RUN make build && cd build && ctest -j"$(nproc)" --output-on-failure -E '^(browser|corpus)\.'
# The binaries without debug info (83 -> 3 MB), in the runtime's layout.
RUN install -D -m 0755 build/cli/atelier /out/usr/local/bin/atelier \
 && objcopy --strip-debug build/cli/atelier-bin /out/usr/local/bin/atelier-bin \
 && mkdir -p /out/usr/local/lib/atelier /out/models \
 && objcopy --strip-debug build/cli/libatelier_video_ffmpeg.so /out/usr/local/lib/atelier/libatelier_video_ffmpeg.so \
 && cp samples/* /out/models/

FROM debian:12-slim AS runtime
ARG WITH_VIDEO=0
COPY scripts/install-deps.sh /tmp/install-deps.sh
RUN /tmp/install-deps.sh runtime $([ "$WITH_VIDEO" = 1 ] && echo video) \
 && rm -rf /var/lib/apt/lists/* /tmp/install-deps.sh \
 && useradd --system --uid 10001 --user-group --home-dir /var/lib/atelier --create-home atelier
COPY --from=build /out/ /
# Configuration is by environment: every `atelier serve` flag is an ATELIER_* variable.
ENV ATELIER_HOST=0.0.0.0 \
    ATELIER_PORT=8080 \
    ATELIER_MODELS=/models \
    ATELIER_DATA_DIR=/var/lib/atelier/data \
    ATELIER_DRAIN_DELAY=5 \
    ATELIER_GRACE=30
USER 10001:10001
VOLUME ["/models", "/var/lib/atelier/data"]
EXPOSE 8080
# Liveness without curl in the image: one HTTP/1.0 request through bash's /dev/tcp.
HEALTHCHECK --interval=10s --timeout=3s --start-period=30s --retries=3 \
  CMD ["/bin/bash", "-c", "exec 3<>/dev/tcp/127.0.0.1/${ATELIER_PORT} && printf 'GET /api/v1/health/live HTTP/1.0\\r\\n\\r\\n' >&3 && head -1 <&3 | grep -q ' 200 '"]
ENTRYPOINT ["atelier"]
CMD ["serve"]
