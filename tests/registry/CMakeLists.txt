# The component registry and its option reader.
symbolizer_test(NAME registry_test SRCS registry_test.cc DEPS sym_registry LABELS registry)
