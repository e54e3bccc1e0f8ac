/* A C logger for the unit tests of the FMI layer: a real variadic function
 * (Rust cannot define one on stable) that formats like printf and records the
 * call into the struct the componentEnvironment points to. */
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

typedef struct {
  int count;
  int status;
  char instance[128];
  char category[64];
  char text[4096];
} capture_t;

void afsmc_capture_logger(void *env, const char *instance, int status,
                          const char *category, const char *message, ...) {
  capture_t *c = (capture_t *)env;
  va_list args;
  if (c == NULL) return;
  c->count += 1;
  c->status = status;
  snprintf(c->instance, sizeof c->instance, "%s", instance ? instance : "(null)");
  snprintf(c->category, sizeof c->category, "%s", category ? category : "(null)");
  va_start(args, message);
  vsnprintf(c->text, sizeof c->text, message, args);
  va_end(args);
}
