/* tests/c/recorded.c on the host: its lines to stdout. */
#include <stdio.h>

#include "recorded.h"

static void put(const char *s) { fputs(s, stdout); }

int main(void) { return afsmc_recorded(put); }
