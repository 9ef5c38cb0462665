# Symbolizer: one image holding the three services (symbolizer-planner, symbolizer-grounder,
# symbolizer-sim) and the `symbolizer` CLI. Multi-stage: a Debian 12 build stage with the -dev
# packages from scripts/debian-packages.txt, and a slim runtime stage with only the shared
# libraries the binaries load, run as a non-root user. How to build and run: docs/deploy.md.
#
#   docker build -t symbolizer:latest .
#   docker run --rm -p 50051:50051 symbolizer:latest symbolizer-planner --listen 0.0.0.0:50051 ...

FROM debian:bookworm AS build
ENV DEBIAN_FRONTEND=noninteractive
# The one dependency list, installed by the one install script (as the README and CI do).
COPY scripts/install-deps.sh scripts/debian-packages.txt /src/scripts/
RUN /src/scripts/install-deps.sh && rm -rf /var/lib/apt/lists/*
COPY . /src
RUN cmake -S /src -B /build -DCMAKE_BUILD_TYPE=Release -DSYMBOLIZER_BUILD_TESTS=OFF \
 && cmake --build /build -j"$(nproc)" \
      --target symbolizer-planner symbolizer-grounder symbolizer-sim symbolizer_cli
RUN install -d /out/bin \
 && install -m 0755 /build/server/symbolizer-planner /build/server/symbolizer-grounder \
      /build/server/symbolizer-sim /build/client/symbolizer /src/deploy/health/symbolizer-health \
      /out/bin/ \
 && /src/deploy/docker/runtime-packages.sh /out/bin/symbolizer-planner \
      /out/bin/symbolizer-grounder /out/bin/symbolizer-sim /out/bin/symbolizer \
      > /out/runtime-packages.txt

FROM debian:bookworm-slim AS runtime
ENV DEBIAN_FRONTEND=noninteractive
COPY --from=build /out/runtime-packages.txt /tmp/runtime-packages.txt
# The libraries the binaries load, plus python3-grpcio for the health-check tool.
RUN apt-get update -qq \
 && xargs -a /tmp/runtime-packages.txt apt-get install -y -qq --no-install-recommends \
      ca-certificates python3 python3-grpcio \
 && rm -rf /var/lib/apt/lists/* /tmp/runtime-packages.txt \
 && useradd --system --uid 10001 --user-group --no-create-home --shell /usr/sbin/nologin symbolizer
COPY --from=build /out/bin/ /usr/local/bin/
USER 10001:10001
WORKDIR /tmp
# gRPC: planner 50051, simulator 50052, grounder 50053.
EXPOSE 50051 50052 50053
CMD ["symbolizer-planner", "--listen", "0.0.0.0:50051"]
