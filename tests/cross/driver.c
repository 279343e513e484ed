/* A minimal FMI 2.0 Co-Simulation master, compiled for each platform the FMU carries (with the
 * FMI headers that fmpy ships), to run a binary on its own platform or under Wine or QEMU.
 *
 * driver LIBRARY GUID RESOURCE_URI START STOP STEP TOLERANCE VR_PHI VR_F_V1 VR_F_V2
 *
 * Runs the experiment with fmi2DoStep at fixed communication steps and prints
 * "t phi F_v1 F_v2" after each (%.17g: every double round-trips). Then checks FMU-state
 * save/restore: the state taken at 90 % of the run (late, so that the QEMU run stays short and
 * the motion has built up) is restored with fmi2SetFMUstate, and once more through
 * fmi2SerializeFMUstate/fmi2DeSerializeFMUstate, and the rest is run again each time; it must
 * reproduce the first run's outputs bit for bit (the same binary and the same inputs).
 * Exits 0 only if every call returned fmi2OK and both replays matched.
 */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2FunctionTypes.h"

#ifdef _WIN32
#include <windows.h>
typedef HMODULE Library;
static Library open_library(const char *path) { return LoadLibraryA(path); }
static void *symbol(Library library, const char *name) {
    return (void *)GetProcAddress(library, name);
}
static void print_load_error(const char *path) {
    fprintf(stderr, "LoadLibrary %s failed: error %lu\n", path, (unsigned long)GetLastError());
}
#else
#include <dlfcn.h>
typedef void *Library;
static Library open_library(const char *path) { return dlopen(path, RTLD_NOW | RTLD_LOCAL); }
static void *symbol(Library library, const char *name) { return dlsym(library, name); }
static void print_load_error(const char *path) {
    fprintf(stderr, "dlopen %s failed: %s\n", path, dlerror());
}
#endif

#define OUTPUTS 3

static void logger(fmi2ComponentEnvironment env, fmi2String instance, fmi2Status status,
                   fmi2String category, fmi2String message, ...) {
    va_list args;
    (void)env;
    fprintf(stderr, "[%d] %s [%s] ", (int)status, instance ? instance : "",
            category ? category : "");
    va_start(args, message);
    vfprintf(stderr, message, args);
    va_end(args);
    fputc('\n', stderr);
}

static Library library;

static void *need(const char *name) {
    void *f = symbol(library, name);
    if (!f) {
        fprintf(stderr, "the library exports no %s\n", name);
        exit(2);
    }
    return f;
}

#define CHECK(call)                                                                   \
    do {                                                                              \
        fmi2Status status_ = (call);                                                  \
        if (status_ != fmi2OK) {                                                      \
            fprintf(stderr, "%s returned status %d (line %d)\n", #call, (int)status_, \
                    __LINE__);                                                        \
            exit(1);                                                                  \
        }                                                                             \
    } while (0)

static fmi2DoStepTYPE *do_step;
static fmi2GetRealTYPE *get_real;
static fmi2ValueReference vr[OUTPUTS];
/* The experiment: n communication steps of `step` from `start` to `stop`. */
static double start, stop, step;
static long n;

/* Communication point i: computed from the start, so that no step size drifts. */
static double point(long i) {
    double t = start + (double)i * step;
    return i >= n || t > stop ? stop : t;
}

/* Steps from point `from` to point `to`, storing the outputs after step i in out[i * OUTPUTS]. */
static void run(fmi2Component c, long from, long to, double *out) {
    long i;
    for (i = from; i < to; i++) {
        double t = point(i), next = point(i + 1);
        CHECK(do_step(c, t, next - t, fmi2True));
        CHECK(get_real(c, vr, OUTPUTS, &out[(i + 1) * OUTPUTS]));
    }
}

static int same(const double *a, const double *b, long from, const char *how) {
    long i;
    for (i = (from + 1) * OUTPUTS; i < (n + 1) * OUTPUTS; i++) {
        if (memcmp(&a[i], &b[i], sizeof(double)) != 0) {
            fprintf(stderr, "%s: output %ld of step %ld is %.17g, not %.17g as before\n", how,
                    i % OUTPUTS, i / OUTPUTS, b[i], a[i]);
            return 0;
        }
    }
    printf("# %s: steps %ld..%ld reproduced bit for bit\n", how, from + 1, n);
    return 1;
}

int main(int argc, char **argv) {
    fmi2CallbackFunctions callbacks = {logger, calloc, free, NULL, NULL};
    double tolerance, *first, *again;
    long snapshot, i;
    int k, ok;
    fmi2Component c;
    fmi2FMUstate state = NULL, restored = NULL;
    size_t size;
    char *bytes;

    if (argc != 11) {
        fprintf(stderr, "usage: %s LIBRARY GUID RESOURCE_URI START STOP STEP TOLERANCE "
                        "VR_PHI VR_F_V1 VR_F_V2\n", argv[0]);
        return 2;
    }
    start = atof(argv[4]);
    stop = atof(argv[5]);
    step = atof(argv[6]);
    tolerance = atof(argv[7]);
    for (k = 0; k < OUTPUTS; k++) vr[k] = (fmi2ValueReference)strtoul(argv[8 + k], NULL, 10);
    n = (long)((stop - start) / step + 0.5);
    snapshot = n - n / 10;

    library = open_library(argv[1]);
    if (!library) {
        print_load_error(argv[1]);
        return 2;
    }
    fmi2GetTypesPlatformTYPE *types_platform = need("fmi2GetTypesPlatform");
    fmi2InstantiateTYPE *instantiate = need("fmi2Instantiate");
    fmi2SetupExperimentTYPE *setup = need("fmi2SetupExperiment");
    fmi2EnterInitializationModeTYPE *enter = need("fmi2EnterInitializationMode");
    fmi2ExitInitializationModeTYPE *exit_init = need("fmi2ExitInitializationMode");
    fmi2GetFMUstateTYPE *get_state = need("fmi2GetFMUstate");
    fmi2SetFMUstateTYPE *set_state = need("fmi2SetFMUstate");
    fmi2FreeFMUstateTYPE *free_state = need("fmi2FreeFMUstate");
    fmi2SerializedFMUstateSizeTYPE *state_size = need("fmi2SerializedFMUstateSize");
    fmi2SerializeFMUstateTYPE *serialize = need("fmi2SerializeFMUstate");
    fmi2DeSerializeFMUstateTYPE *deserialize = need("fmi2DeSerializeFMUstate");
    fmi2TerminateTYPE *terminate = need("fmi2Terminate");
    fmi2FreeInstanceTYPE *free_instance = need("fmi2FreeInstance");
    do_step = need("fmi2DoStep");
    get_real = need("fmi2GetReal");
    if (strcmp(types_platform(), fmi2TypesPlatform) != 0) {
        fprintf(stderr, "fmi2GetTypesPlatform: %s, not %s\n", types_platform(), fmi2TypesPlatform);
        return 1;
    }

    c = instantiate("driver", fmi2CoSimulation, argv[2], argv[3], &callbacks, fmi2False,
                    fmi2False);
    if (!c) {
        fprintf(stderr, "fmi2Instantiate returned NULL\n");
        return 1;
    }
    CHECK(setup(c, fmi2True, tolerance, start, fmi2True, stop));
    CHECK(enter(c));
    CHECK(exit_init(c));

    first = calloc((size_t)(n + 1) * OUTPUTS, sizeof(double));
    again = calloc((size_t)(n + 1) * OUTPUTS, sizeof(double));
    if (!first || !again) return 2;
    CHECK(get_real(c, vr, OUTPUTS, first));
    run(c, 0, snapshot, first);
    CHECK(get_state(c, &state));
    CHECK(state_size(c, state, &size));
    bytes = malloc(size);
    if (!bytes) return 2;
    CHECK(serialize(c, state, bytes, size));
    run(c, snapshot, n, first);
    for (i = 0; i <= n; i++) {
        printf("%.17g %.17g %.17g %.17g\n", point(i), first[i * OUTPUTS],
               first[i * OUTPUTS + 1], first[i * OUTPUTS + 2]);
    }

    CHECK(set_state(c, state));
    run(c, snapshot, n, again);
    ok = same(first, again, snapshot, "fmi2SetFMUstate");
    CHECK(deserialize(c, bytes, size, &restored));
    CHECK(set_state(c, restored));
    memset(again, 0, (size_t)(n + 1) * OUTPUTS * sizeof(double));
    run(c, snapshot, n, again);
    ok &= same(first, again, snapshot, "fmi2DeSerializeFMUstate");

    CHECK(free_state(c, &state));
    CHECK(free_state(c, &restored));
    CHECK(terminate(c));
    free_instance(c);
    free(bytes);
    free(first);
    free(again);
    return ok ? 0 : 1;
}
