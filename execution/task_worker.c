/* Linux (_GNU_SOURCE, defined for the whole build): a thread's own nice
 * by setpriority on its tid. */
#include "task_worker.h"

#include <errno.h>
#include <pthread.h>
#include <sched.h>
#include <semaphore.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <time.h>
#include <unistd.h>

/* How long the worker sleeps while its previous result waits to be
 * collected, and the waiting collector between two looks, ns. */
#define POLL_NS 50000L
/* The worker's nice value: on a loaded machine the set-up (f0, ms of CPU
 * per primitive) yields the cores to the ticks, the plant's and ours. */
#define WORKER_NICE 10

struct task_worker {
  exec_node_t *node;
  pthread_t thread;
  sem_t wake;
  _Atomic(firas_exec_task_t *) mailbox;
  atomic_int stop;
  atomic_long submitted, finished; /* in flight = submitted - finished */
};

static void nap(void)
{
  struct timespec ts = {0, POLL_NS};
  nanosleep(&ts, NULL);
}

static void release(task_worker_t *w, firas_exec_task_t *t)
{
  firas_exec_task_t_destroy(t);
  atomic_fetch_add(&w->finished, 1);
}

/* Prepares t, waiting while the previous result is not collected; a newer
 * task arriving meanwhile replaces t. */
static void set_up(task_worker_t *w, firas_exec_task_t *t)
{
  while (!exec_task_prepare(w->node, t)) {
    if (atomic_load(&w->stop))
      break;
    firas_exec_task_t *newer = atomic_exchange(&w->mailbox, NULL);
    if (newer) {
      release(w, t);
      t = newer;
    }
    nap();
  }
  release(w, t);
}

static void *worker_main(void *arg)
{
  task_worker_t *w = arg;
  /* Linux: a thread's nice is its own (best effort: never a failure) */
  (void)setpriority(PRIO_PROCESS, (id_t)syscall(SYS_gettid), WORKER_NICE);
  while (!atomic_load(&w->stop)) {
    if (sem_wait(&w->wake) != 0 && errno == EINTR)
      continue;
    firas_exec_task_t *t = atomic_exchange(&w->mailbox, NULL);
    if (t)
      set_up(w, t);
  }
  return NULL;
}

firas_status_t task_worker_start(exec_node_t *node, task_worker_t **out)
{
  if (out)
    *out = NULL;
  if (!node || !out)
    return FIRAS_ERR_INVALID_ARG;
  task_worker_t *w = calloc(1, sizeof *w);
  if (!w)
    return FIRAS_ERR_NOMEM;
  w->node = node;
  atomic_init(&w->mailbox, NULL);
  if (sem_init(&w->wake, 0, 0) != 0) {
    free(w);
    return FIRAS_ERR_NOMEM;
  }
  /* an ordinary thread whatever the process's scheduling (a real-time
   * policy set on the tick's thread is not for the set-up) */
  pthread_attr_t attr;
  pthread_attr_init(&attr);
  pthread_attr_setinheritsched(&attr, PTHREAD_EXPLICIT_SCHED);
  pthread_attr_setschedpolicy(&attr, SCHED_OTHER);
  struct sched_param sp = {.sched_priority = 0};
  pthread_attr_setschedparam(&attr, &sp);
  const int rc = pthread_create(&w->thread, &attr, worker_main, w);
  pthread_attr_destroy(&attr);
  if (rc != 0) {
    sem_destroy(&w->wake);
    free(w);
    return FIRAS_ERR_NOMEM;
  }
  *out = w;
  return FIRAS_OK;
}

void task_worker_stop(task_worker_t *w)
{
  if (!w)
    return;
  atomic_store(&w->stop, 1);
  sem_post(&w->wake);
  pthread_join(w->thread, NULL);
  firas_exec_task_t *t = atomic_exchange(&w->mailbox, NULL);
  if (t)
    release(w, t);
  sem_destroy(&w->wake);
  free(w);
}

void task_worker_submit(task_worker_t *w, firas_exec_task_t *task)
{
  atomic_fetch_add(&w->submitted, 1);
  firas_exec_task_t *old = atomic_exchange(&w->mailbox, task);
  if (old) /* not started: superseded */
    release(w, old);
  sem_post(&w->wake);
}

long task_worker_in_flight(const task_worker_t *w)
{
  return atomic_load(&w->submitted) - atomic_load(&w->finished);
}

exec_task_result_t task_worker_collect(task_worker_t *w, int wait)
{
  exec_task_result_t r = exec_task_collect(w->node);
  while (wait) {
    /* read before collecting: a set-up counted finished has stored its
     * result, so this collect sees it */
    const long flying = task_worker_in_flight(w);
    const exec_task_result_t c = exec_task_collect(w->node);
    if (c != EXEC_TASK_NONE) {
      if (r != EXEC_TASK_ACCEPTED) /* any start is the one to report */
        r = c;
    } else if (flying == 0) {
      break; /* everything handed over is collected */
    } else {
      nap();
    }
  }
  return r;
}
