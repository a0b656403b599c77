/* A real C caller of FlexTrip.so: loads every export with dlsym and drives the FMU through good and bad
 * call sequences, with a variadic logger that formats like a C importer does. Run by
 * tests/python/test_c_caller.py (also under valgrind when it is installed). Exit code 0 = all checks held.
 * The declarations below follow the FMI 2.0 standard's fmi2TypesPlatform.h / fmi2FunctionTypes.h. */
#include <dlfcn.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef void *fmi2Component;
typedef void *fmi2ComponentEnvironment;
typedef void *fmi2FMUstate;
typedef unsigned int fmi2ValueReference;
typedef double fmi2Real;
typedef int fmi2Integer;
typedef int fmi2Boolean;
typedef char fmi2Char;
typedef const fmi2Char *fmi2String;
typedef char fmi2Byte;
typedef enum { fmi2OK, fmi2Warning, fmi2Discard, fmi2Error, fmi2Fatal, fmi2Pending } fmi2Status;
typedef enum { fmi2ModelExchange, fmi2CoSimulation } fmi2Type;
typedef struct {
    void (*logger)(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String, ...);
    void *(*allocateMemory)(size_t, size_t);
    void (*freeMemory)(void *);
    void (*stepFinished)(fmi2ComponentEnvironment, fmi2Status);
    fmi2ComponentEnvironment componentEnvironment;
} fmi2CallbackFunctions;

static const char *NAMES[44] = {
    "fmi2GetTypesPlatform", "fmi2GetVersion", "fmi2SetDebugLogging", "fmi2Instantiate", "fmi2FreeInstance",
    "fmi2SetupExperiment", "fmi2EnterInitializationMode", "fmi2ExitInitializationMode", "fmi2Terminate",
    "fmi2Reset", "fmi2GetReal", "fmi2GetInteger", "fmi2GetBoolean", "fmi2GetString", "fmi2SetReal",
    "fmi2SetInteger", "fmi2SetBoolean", "fmi2SetString", "fmi2GetFMUstate", "fmi2SetFMUstate",
    "fmi2FreeFMUstate", "fmi2SerializedFMUstateSize", "fmi2SerializeFMUstate", "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative", "fmi2EnterEventMode", "fmi2NewDiscreteStates",
    "fmi2EnterContinuousTimeMode", "fmi2CompletedIntegratorStep", "fmi2SetTime", "fmi2SetContinuousStates",
    "fmi2GetDerivatives", "fmi2GetEventIndicators", "fmi2GetContinuousStates",
    "fmi2GetNominalsOfContinuousStates", "fmi2SetRealInputDerivatives", "fmi2GetRealOutputDerivatives",
    "fmi2DoStep", "fmi2CancelStep", "fmi2GetStatus", "fmi2GetRealStatus", "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus", "fmi2GetStringStatus"};

static int failures = 0;
static int log_count = 0;
static char last_log[1024];

#define CHECK(cond)                                                       \
    do {                                                                  \
        if (!(cond)) {                                                    \
            fprintf(stderr, "caller.c:%d: check failed: %s\n", __LINE__, #cond); \
            failures++;                                                   \
        }                                                                 \
    } while (0)

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status, fmi2String category,
                   fmi2String message, ...) {
    (void)env;
    (void)name;
    (void)status;
    (void)category;
    va_list args;
    va_start(args, message);
    vsnprintf(last_log, sizeof last_log, message, args);
    va_end(args);
    log_count++;
}

typedef fmi2Component (*InstantiateT)(fmi2String, fmi2Type, fmi2String, fmi2String, const fmi2CallbackFunctions *,
                                     fmi2Boolean, fmi2Boolean);
typedef fmi2Status (*Comp)(fmi2Component);
typedef void (*Free)(fmi2Component);
typedef fmi2Status (*Setup)(fmi2Component, fmi2Boolean, fmi2Real, fmi2Real, fmi2Boolean, fmi2Real);
typedef fmi2Status (*RealIO)(fmi2Component, const fmi2ValueReference *, size_t, fmi2Real *);
typedef fmi2Status (*SetRealF)(fmi2Component, const fmi2ValueReference *, size_t, const fmi2Real *);
typedef fmi2Status (*DoStepF)(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean);
typedef fmi2Status (*GetState)(fmi2Component, fmi2FMUstate *);
typedef fmi2Status (*SetState)(fmi2Component, fmi2FMUstate);
typedef fmi2Status (*SizeF)(fmi2Component, fmi2FMUstate, size_t *);
typedef fmi2Status (*SerF)(fmi2Component, fmi2FMUstate, fmi2Byte *, size_t);
typedef fmi2Status (*DeserF)(fmi2Component, const fmi2Byte *, size_t, fmi2FMUstate *);
typedef fmi2Status (*DebugF)(fmi2Component, fmi2Boolean, size_t, const fmi2String *);
typedef const char *(*StrF)(void);

int main(int argc, char **argv) {
    if (argc != 3) {
        fprintf(stderr, "usage: caller LIBRARY GUID\n");
        return 2;
    }
    void *lib = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
    if (!lib) {
        fprintf(stderr, "dlopen: %s\n", dlerror());
        return 2;
    }
    for (int k = 0; k < 44; k++) CHECK(dlsym(lib, NAMES[k]) != NULL);
#define SYM(type, name) type name = (type)dlsym(lib, "fmi2" #name)
    SYM(StrF, GetVersion);
    SYM(StrF, GetTypesPlatform);
    SYM(InstantiateT, Instantiate);
    SYM(Free, FreeInstance);
    SYM(Setup, SetupExperiment);
    SYM(Comp, EnterInitializationMode);
    SYM(Comp, ExitInitializationMode);
    SYM(Comp, Reset);
    SYM(Comp, Terminate);
    SYM(Comp, EnterEventMode);
    SYM(RealIO, GetReal);
    SYM(SetRealF, SetReal);
    SYM(DoStepF, DoStep);
    SYM(GetState, GetFMUstate);
    SYM(SetState, SetFMUstate);
    SYM(GetState, FreeFMUstate);
    SYM(SizeF, SerializedFMUstateSize);
    SYM(SerF, SerializeFMUstate);
    SYM(DeserF, DeSerializeFMUstate);
    SYM(DebugF, SetDebugLogging);

    CHECK(strcmp(GetVersion(), "2.0") == 0);
    CHECK(strcmp(GetTypesPlatform(), "default") == 0);

    fmi2CallbackFunctions cb = {logger, calloc, free, NULL, NULL};
    const char *guid = argv[2];
    /* refused instantiations: NULL callbacks, wrong GUID, Model Exchange, NULL name */
    CHECK(Instantiate("a", fmi2CoSimulation, guid, NULL, NULL, 0, 0) == NULL);
    int before = log_count;
    CHECK(Instantiate("a", fmi2CoSimulation, "{wrong}", NULL, &cb, 0, 0) == NULL);
    CHECK(log_count == before + 1 && strstr(last_log, "does not match") != NULL);
    CHECK(Instantiate("a", fmi2ModelExchange, guid, NULL, &cb, 0, 0) == NULL);
    CHECK(Instantiate(NULL, fmi2CoSimulation, guid, NULL, &cb, 0, 0) == NULL);
    CHECK(Instantiate("a", (fmi2Type)7, guid, NULL, &cb, 0, 0) == NULL);
    CHECK(Instantiate("a", fmi2CoSimulation, guid, "http://example.com/x", &cb, 0, 0) == NULL);

    /* NULL instances never crash */
    CHECK(DoStep(NULL, 0.0, 1.0, 1) == fmi2Error);
    CHECK(Reset(NULL) == fmi2Error);
    FreeInstance(NULL);

    fmi2Component c = Instantiate("c", fmi2CoSimulation, guid, "file:///tmp/flex%20trip/resources", &cb, 0, 1);
    fmi2Component d = Instantiate("d", fmi2CoSimulation, guid, "file://localhost/tmp/resources", &cb, 0, 0);
    CHECK(c != NULL && d != NULL);
    /* unknown category with a percent: the message arrives intact through "%s" */
    const fmi2String cats[1] = {"50%d%s%n"};
    CHECK(SetDebugLogging(c, 1, 1, cats) == fmi2Error);
    CHECK(strstr(last_log, "50%d%s%n") != NULL);
    CHECK(Reset(c) == fmi2OK);
    /* illegal sequence */
    before = log_count;
    CHECK(DoStep(c, 0.0, 1.0, 1) == fmi2Error);
    CHECK(log_count == before + 1 && strstr(last_log, "illegal call sequence") != NULL);
    CHECK(Reset(c) == fmi2OK);
    CHECK(EnterEventMode(c) == fmi2Error);
    CHECK(Reset(c) == fmi2OK);

    fmi2ValueReference vr_i = 1, vr_out[3] = {201, 302, 203};
    fmi2Real out[3];
    CHECK(SetupExperiment(c, 0, 0.0, 0.0, 1, 100.0) == fmi2OK);
    CHECK(EnterInitializationMode(c) == fmi2OK);
    CHECK(ExitInitializationMode(c) == fmi2OK);
    /* n == 0 with NULL arrays is fine; n > 0 with NULL is an error */
    CHECK(GetReal(c, NULL, 0, NULL) == fmi2OK);
    CHECK(GetReal(c, NULL, 1, out) == fmi2Error);
    CHECK(Reset(c) == fmi2OK);
    CHECK(SetupExperiment(c, 0, 0.0, 0.0, 1, 100.0) == fmi2OK);
    CHECK(EnterInitializationMode(c) == fmi2OK);
    CHECK(ExitInitializationMode(c) == fmi2OK);

    fmi2Real i = 480.0, t = 0.0;
    fmi2FMUstate s = NULL;
    for (int k = 0; k < 50; k++) {
        CHECK(SetReal(c, &vr_i, 1, &i) == fmi2OK);
        CHECK(DoStep(c, t, 1.0, 1) == fmi2OK);
        t += 1.0;
        if (k == 19) CHECK(GetFMUstate(c, &s) == fmi2OK);
    }
    CHECK(GetReal(c, vr_out, 3, out) == fmi2OK);
    fmi2Real ref[3] = {out[0], out[1], out[2]};
    /* restore, re-run, compare bit for bit */
    CHECK(SetFMUstate(c, s) == fmi2OK);
    t = 20.0;
    for (int k = 20; k < 50; k++) {
        CHECK(SetReal(c, &vr_i, 1, &i) == fmi2OK);
        CHECK(DoStep(c, t, 1.0, 1) == fmi2OK);
        t += 1.0;
    }
    CHECK(GetReal(c, vr_out, 3, out) == fmi2OK);
    CHECK(memcmp(out, ref, sizeof ref) == 0);
    /* serialize: a short buffer is refused, the right one works, truncated bytes are refused */
    size_t n = 0;
    CHECK(SerializedFMUstateSize(c, s, &n) == fmi2OK && n > 52);
    fmi2Byte *buf = malloc(n);
    CHECK(SerializeFMUstate(c, s, buf, n - 1) == fmi2Error);
    CHECK(Reset(c) == fmi2OK);
    CHECK(SerializeFMUstate(c, s, buf, n) == fmi2OK);
    fmi2FMUstate s2 = NULL;
    CHECK(DeSerializeFMUstate(c, buf, n / 2, &s2) == fmi2Error && s2 == NULL);
    CHECK(DeSerializeFMUstate(c, buf, n, &s2) == fmi2OK && s2 != NULL);
    /* a state of another instance, or a made-up pointer, is refused without being dereferenced */
    int dummy = 0;
    CHECK(SetFMUstate(d, s2) == fmi2Error);
    CHECK(SetFMUstate(c, (fmi2FMUstate)&dummy) == fmi2Error);
    CHECK(SetFMUstate(c, s2) == fmi2OK);
    CHECK(FreeFMUstate(c, &s2) == fmi2OK && s2 == NULL);
    CHECK(FreeFMUstate(c, &s2) == fmi2OK);
    free(buf);
    /* a still-held state is freed with its instance */
    FreeInstance(c);
    CHECK(Terminate(d) == fmi2Error);
    FreeInstance(d);
    dlclose(lib);
    if (failures) fprintf(stderr, "%d check(s) failed\n", failures);
    else printf("caller.c: all checks passed (%d log messages)\n", log_count);
    return failures ? 1 : 0;
}
