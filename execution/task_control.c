/* An EXEC_TASK's header as the control law's task (task_control.h). */
#include "firas/task_control.h"

#include <string.h>

firas_status_t firas_control_task_from_msg(const firas_exec_task_t *t,
                                           firas_control_task_t *ct)
{
  if (!t || !ct)
    return FIRAS_ERR_INVALID_ARG;
  memset(ct, 0, sizeof *ct);
  if (t->num_posture < 0 || t->num_posture > FIRAS_MAX_JOINTS ||
      (t->num_posture > 0 && (!t->posture_q || !t->posture_kq)))
    return FIRAS_ERR_INVALID_ARG;
  memcpy(ct->goal, t->goal, sizeof ct->goal);
  memcpy(ct->kp, t->kp, sizeof ct->kp);
  ct->xi1 = t->xi1;
  ct->xi2 = t->xi2;
  ct->goal_radius = t->goal_radius;
  ct->attitude = (firas_attitude_kind_t)t->attitude;
  if (ct->attitude != FIRAS_ATTITUDE_NONE) {
    memcpy(ct->tool_axis, t->tool_axis, sizeof ct->tool_axis);
    memcpy(ct->attitude_direction, t->attitude_direction, sizeof ct->attitude_direction);
    memcpy(ct->attitude_rpy, t->attitude_rpy, sizeof ct->attitude_rpy);
    ct->attitude_gain = t->attitude_gain;
    ct->attitude_damping = t->attitude_damping;
  }
  ct->num_posture = t->num_posture;
  for (int j = 0; j < t->num_posture; j++) {
    ct->posture_q[j] = t->posture_q[j];
    ct->posture_kq[j] = t->posture_kq[j];
  }
  return FIRAS_OK;
}
