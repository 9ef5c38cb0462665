# Symbolizer: one image holding the three services (symbolizer-planner, symbolizer-grounder,
# symbolizer-sim) and the `symbolizer` CLI. How to build and run it: docs/deploy.md.
#
#   docker build --network host -t symbolizer:latest .
#
# Stages:
#   build    Debian 12 with the -dev packages of scripts/debian-packages.txt; compiles the
#            services and the CLI. Only the source folders the build reads are copied, each
#            after the dependency layer, so editing docs, tests or deploy files reuses the
#            compiled layer.
#   base     debian:bookworm-slim with python3-grpcio (for symbolizer-health) and the user.
#   libs     the shared libraries the binaries load (ldd) that base does not already have.
#            Copying the libraries, not installing their packages, keeps apt from pulling in
#            what the binaries never load (libopencv-core's package alone brings TBB and
#            friends; OpenCV's codec module, which would bring GDAL, is not linked at all).
#   runtime  base + those libraries + the binaries; non-root.

FROM debian:bookworm AS build
ENV DEBIAN_FRONTEND=noninteractive
# The one dependency list, installed by the one install script (as the README and CI do).
COPY scripts/install-deps.sh scripts/debian-packages.txt /src/scripts/
RUN /src/scripts/install-deps.sh && rm -rf /var/lib/apt/lists/*
COPY CMakeLists.txt /src/
COPY cmake /src/cmake
COPY core /src/core
COPY sim /src/sim
COPY proto /src/proto
COPY server /src/server
COPY client /src/client
ARG BUILD_JOBS=2
RUN cmake -S /src -B /build -DCMAKE_BUILD_TYPE=Release -DSYMBOLIZER_BUILD_TESTS=OFF \
 && cmake --build /build -j"${BUILD_JOBS}" \
      --target symbolizer-planner symbolizer-grounder symbolizer-sim symbolizer_cli \
 && install -d /out/bin \
 && install -m 0755 /build/server/symbolizer-planner /build/server/symbolizer-grounder \
      /build/server/symbolizer-sim /build/client/symbolizer /out/bin/ \
 && strip --strip-unneeded /out/bin/*
COPY deploy/docker/runtime-libs.sh /src/deploy/docker/
RUN /src/deploy/docker/runtime-libs.sh /out/lib /out/bin/*

FROM debian:bookworm-slim AS base
ENV DEBIAN_FRONTEND=noninteractive
# apt-get clean: Docker Hub's images drop the downloaded .deb files by themselves, one made with
# debootstrap (../shared/tools/local-docker.sh) keeps them (90 MB) unless told.
RUN apt-get update -qq \
 && apt-get install -y -qq --no-install-recommends ca-certificates python3 python3-grpcio \
 && apt-get clean \
 && rm -rf /var/lib/apt/lists/* /var/cache/apt/* /var/cache/debconf/*-old /var/log/apt \
      /var/log/dpkg.log \
 && useradd --system --uid 10001 --user-group --no-create-home --shell /usr/sbin/nologin symbolizer

FROM base AS libs
COPY --from=build /out/lib/ /tmp/lib/
# Drop what base already provides (glibc, libstdc++, OpenSSL, ...): one copy of each library.
RUN cd /tmp/lib && for lib in *; do \
      if ldconfig -p | grep -q "^[[:space:]]*$lib "; then rm "$lib"; fi; \
    done

FROM base AS runtime
COPY --from=libs /tmp/lib/ /usr/local/lib/symbolizer/
RUN echo /usr/local/lib/symbolizer > /etc/ld.so.conf.d/symbolizer.conf && ldconfig
COPY --from=build /out/bin/ /usr/local/bin/
COPY deploy/health/symbolizer-health /usr/local/bin/
# Fail the build, not the first container, if a library is missing.
RUN if ldd /usr/local/bin/symbolizer* 2> /dev/null | grep "not found"; then exit 1; fi \
 && for server in symbolizer-planner symbolizer-grounder symbolizer-sim; do \
      "$server" --version > /dev/null || exit 1; \
    done
USER 10001:10001
WORKDIR /tmp
# gRPC: planner 50051, simulator 50052, grounder 50053; metrics 9091-9093 (docs/deploy.md).
EXPOSE 50051 50052 50053
CMD ["symbolizer-planner", "--listen", "0.0.0.0:50051"]
