// LD_PRELOAD shim that widens a race window in Mesa's llvmpipe: each condition broadcast made by a
// thread other than the process's main thread is followed by a 0.2 ms sleep. In lp_fence_signal
// the broadcast sits between the fence count's increment and the unlock of the fence's mutex, the
// window in which the main thread can see the fence signalled (lp_fence_signalled reads the count
// without the lock), free it, and have the unlock write into freed memory. See reproduce.sh.
#define _GNU_SOURCE
#include <dlfcn.h>
#include <pthread.h>
#include <stdio.h>
#include <time.h>
#include <unistd.h>

static int (*real_broadcast)(pthread_cond_t*);
static long broadcasts, delayed;

__attribute__((destructor)) static void Report(void) {
  fprintf(stderr, "widen_race: %ld broadcasts, %ld delayed\n", broadcasts, delayed);
}

int pthread_cond_broadcast(pthread_cond_t* condition) {
  if (real_broadcast == NULL) real_broadcast = (int (*)(pthread_cond_t*))dlsym(RTLD_NEXT, "pthread_cond_broadcast");
  const int result = real_broadcast(condition);
  __atomic_add_fetch(&broadcasts, 1, __ATOMIC_RELAXED);
  if (gettid() != getpid()) {
    __atomic_add_fetch(&delayed, 1, __ATOMIC_RELAXED);
    const struct timespec pause = {0, 200000};
    nanosleep(&pause, NULL);
  }
  return result;
}
