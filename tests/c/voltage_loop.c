/* The paper's closed loop in C: the voltage AFSMC of the C API
   (libafsmc_capi) controls the ArmPlant FMU, loaded with dlopen and driven
   through its FMI 2.0 functions, as the Rust master drives it (Gauss-Seidel,
   1 ms). Prints the command of every step as the bits of the doubles, for
   tests/capi.rs to compare with the FMU loop.

   usage: voltage_loop PLANT.so GUID STEPS VR_U1..3 VR_X1..3 VR_Q1..3 VR_I1..3 VR_ACTUATION */
#include <dlfcn.h>
#include <inttypes.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "afsmc.h"

/* The few FMI 2.0 declarations this program needs (FMI 2.0.5, 2_1). */
typedef void *Component;
typedef struct {
    void (*logger)(void *, const char *, int, const char *, const char *, ...);
    void *(*allocate)(size_t, size_t);
    void (*free)(void *);
    void (*step_finished)(void *, int);
    void *environment;
} Callbacks;

static void logger(void *env, const char *name, int status, const char *cat, const char *msg, ...) {
    (void)env;
    (void)cat;
    fprintf(stderr, "%s (status %d): %s\n", name, status, msg);
}

static void *symbol(void *lib, const char *name) {
    void *f = dlsym(lib, name);
    if (!f) {
        fprintf(stderr, "no %s in the plant library\n", name);
        exit(2);
    }
    return f;
}

#define CHECK(call)                                                  \
    do {                                                             \
        int s_ = (call);                                             \
        if (s_ != 0) {                                               \
            fprintf(stderr, "%s failed with status %d\n", #call, s_); \
            return 1;                                                \
        }                                                            \
    } while (0)

static void print_u(long k, const double u[3]) {
    uint64_t b[3];
    memcpy(b, u, sizeof b);
    printf("%ld %016" PRIx64 " %016" PRIx64 " %016" PRIx64 "\n", k, b[0], b[1], b[2]);
}

int main(int argc, char **argv) {
    if (argc != 17) {
        fprintf(stderr, "usage: voltage_loop PLANT.so GUID STEPS 13 value references\n");
        return 2;
    }
    unsigned vr[13];
    for (int k = 0; k < 13; k++) vr[k] = (unsigned)strtoul(argv[4 + k], NULL, 10);
    const unsigned *vr_u = vr, *vr_y = vr + 3; /* X, q, I: nine outputs */
    long steps = strtol(argv[3], NULL, 10);
    const double h = 1e-3;

    void *lib = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
    if (!lib) {
        fprintf(stderr, "dlopen: %s\n", dlerror());
        return 2;
    }
    Component (*instantiate)(const char *, int, const char *, const char *, const Callbacks *, int, int) =
        (Component(*)(const char *, int, const char *, const char *, const Callbacks *, int, int))symbol(lib, "fmi2Instantiate");
    int (*setup)(Component, int, double, double, int, double) =
        (int (*)(Component, int, double, double, int, double))symbol(lib, "fmi2SetupExperiment");
    int (*enter_init)(Component) = (int (*)(Component))symbol(lib, "fmi2EnterInitializationMode");
    int (*exit_init)(Component) = (int (*)(Component))symbol(lib, "fmi2ExitInitializationMode");
    int (*set_real)(Component, const unsigned *, size_t, const double *) =
        (int (*)(Component, const unsigned *, size_t, const double *))symbol(lib, "fmi2SetReal");
    int (*get_real)(Component, const unsigned *, size_t, double *) =
        (int (*)(Component, const unsigned *, size_t, double *))symbol(lib, "fmi2GetReal");
    int (*set_integer)(Component, const unsigned *, size_t, const int *) =
        (int (*)(Component, const unsigned *, size_t, const int *))symbol(lib, "fmi2SetInteger");
    int (*do_step)(Component, double, double, int) = (int (*)(Component, double, double, int))symbol(lib, "fmi2DoStep");
    int (*terminate)(Component) = (int (*)(Component))symbol(lib, "fmi2Terminate");
    void (*free_instance)(Component) = (void (*)(Component))symbol(lib, "fmi2FreeInstance");

    Callbacks cb = {logger, calloc, free, NULL, NULL};
    Component plant = instantiate("plant", 1 /* fmi2CoSimulation */, argv[2], NULL, &cb, 0, 0);
    if (!plant) return 1;
    int actuation = 1; /* voltage, as build/AfsmcLoop.ssp binds it */
    CHECK(set_integer(plant, &vr[12], 1, &actuation));
    CHECK(setup(plant, 0, 0.0, 0.0, 1, (double)steps * h));
    CHECK(enter_init(plant));
    CHECK(exit_init(plant));

    AfsmcVoltageParams p;
    afsmc_voltage_params_default(&p);
    AfsmcVoltage ctrl;
    AfsmcError err;
    if (afsmc_voltage_init(&ctrl, &p, &err) != AFSMC_STATUS_OK) {
        fprintf(stderr, "init: %s: %s\n", err.name, err.message);
        return 1;
    }
    AfsmcVoltageInputs in;
    memset(&in, 0, sizeof in);
    AfsmcVoltageOutputs out;
    double y[9];
    CHECK(get_real(plant, vr_y, 9, y));
    memcpy(in.X, y, sizeof in.X);
    memcpy(in.q, y + 3, sizeof in.q);
    memcpy(in.I, y + 6, sizeof in.I);
    if (afsmc_voltage_output(&ctrl, 0.0, &in, &out, &err) != AFSMC_STATUS_OK) {
        fprintf(stderr, "output: %s: %s\n", err.name, err.message);
        return 1;
    }
    print_u(0, out.u); /* the command of Initialization Mode */
    for (long k = 0; k < steps; k++) {
        double t = (double)k * h; /* from the step count, as the master */
        CHECK(get_real(plant, vr_y, 9, y));
        memcpy(in.X, y, sizeof in.X);
        memcpy(in.q, y + 3, sizeof in.q);
        memcpy(in.I, y + 6, sizeof in.I);
        if (afsmc_voltage_step(&ctrl, t, h, &in, &out, &err) != AFSMC_STATUS_OK) {
            fprintf(stderr, "step %ld: %s: %s\n", k, err.name, err.message);
            return 1;
        }
        print_u(k + 1, out.u);
        CHECK(set_real(plant, vr_u, 3, out.u));
        CHECK(do_step(plant, t, h, 1));
    }
    CHECK(terminate(plant));
    free_instance(plant);
    return 0;
}
