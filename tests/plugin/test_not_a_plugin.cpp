// A shared library named like a plugin but without the entry point.
extern "C" int mrqp_something_else() {
  return 42;
}
