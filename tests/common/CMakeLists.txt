# common: every row of the units table against its definition; atomic writes under a fault;
# the name tables and list splitting; the header rules of ARCHITECTURE.md; number printing; the heap policy.
twistfit_add_test(test_common SOURCES test_units.cc test_atomic_file.cc test_architecture.cc test_names.cc test_format.cc test_heap.cc LIBS twistfit::common)
