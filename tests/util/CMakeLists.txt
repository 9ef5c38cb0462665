# core/util: the LRU cache and the seeded generator.
symbolizer_test(NAME util_test SRCS lru_cache_test.cc rng_test.cc DEPS sym_util absl::hash
                absl::flat_hash_map LABELS unit)
