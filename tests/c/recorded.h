/* tests/c/recorded.c: every law of the C API on recorded inputs. */
#ifndef RECORDED_H
#define RECORDED_H
#define RECORDED_STEPS 200
/* Runs the laws and writes one line per law and step through `put`;
   returns 0, or 1 if an init was refused. */
int afsmc_recorded(void (*put)(const char *));
#endif
