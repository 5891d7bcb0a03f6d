# ThreadSanitizer build of the tests whose code runs on several threads at once (the runtime loop with
# its ground-truth worker, log writer and plug-ins' threads). quickstart.sh test builds and runs only
# those (TSan cannot be combined with ASan, and a whole third build would double CI time).
set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "")
set(HAPTEL_WERROR ON CACHE BOOL "")
set(HAPTEL_SANITIZE "thread" CACHE STRING "")
