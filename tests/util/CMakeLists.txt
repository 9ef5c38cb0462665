# core/util: the LRU cache, the seeded generator, the TLS file reader.
symbolizer_test(NAME util_test SRCS lru_cache_test.cc rng_test.cc tls_files_test.cc DEPS sym_util absl::hash
                absl::flat_hash_map LABELS unit)
