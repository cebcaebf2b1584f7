/**
 * @file model.h
 * @brief Serial-chain kinematics and dynamics (model/data split).
 *
 * A firas_model_t is built once from a scenario and never changes; a
 * firas_data_t is the workspace for one thread. Functions that take a data
 * read the configuration last given to firas_fk(); only the create
 * functions allocate. Units: SI (m, rad, kg, s); a joint's coordinate is
 * rad (revolute) or m (prismatic).
 *
 * Frames: link i (0-based) is moved by joint i. Its frame is
 *   T_i = T_{i-1} * origin_i * motion_i(q_i),   T_{-1} = base,
 * motion a rotation about (revolute) or translation along (prismatic) the
 * joint axis. Matrices are row-major; a Jacobian is 3 x n.
 */
#ifndef FIRAS_MODEL_H
#define FIRAS_MODEL_H

#include <stddef.h>

#include "firas/scenario.h"
#include "firas/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/**
 * The one rpy -> rotation of the tree (kinematics, the world's primitives,
 * the plant's geometry): R = Rz(yaw) Ry(pitch) Rx(roll) for URDF fixed-axis
 * roll, pitch, yaw rpy = {r, p, y} (rad), row-major (R[3 * i + j] is row i,
 * column j): a vector v given in the rotated frame is R v in the parent
 * frame. Pure; does not allocate.
 * @return FIRAS_OK; FIRAS_ERR_INVALID_ARG if a pointer is NULL (R untouched).
 */
firas_status_t firas_rpy_to_matrix(const double rpy[3], double R[9]);

/**
 * A bound on how far the tool point can get from the arm's first joint,
 * whatever q: *reach (m) = the sum of every later joint's origin offset
 * |arm.joints[j].origin.xyz| (j >= 1), every prismatic joint's farthest
 * travel max(|lower|, |upper|) and the tool offset |tool|. `first`
 * receives the first joint's frame origin, world frame, m (the base pose
 * applied to arm.joints[0].origin.xyz: fixed whatever q). No configuration
 * puts the tool point farther from `first` than *reach. Pure; does not
 * allocate.
 * @return FIRAS_OK; FIRAS_ERR_INVALID_ARG if a pointer is NULL or the arm
 *         has no joint.
 */
firas_status_t firas_arm_reach(const firas_scenario_t *sc, double first[3],
                               double *reach);

typedef struct firas_model firas_model_t;
typedef struct firas_data firas_data_t;

/**
 * Builds the model of sc's arm (base, joints, links, tool, gravity); sc is
 * read only during the call. Allocates the model; *out is owned by the
 * caller (firas_model_destroy); it is NULL after FIRAS_ERR_SIZE or
 * FIRAS_ERR_NOMEM.
 * @return FIRAS_OK; FIRAS_ERR_INVALID_ARG (NULL pointer); FIRAS_ERR_SIZE
 *         (num_joints not in 1..FIRAS_MAX_JOINTS); FIRAS_ERR_NOMEM.
 */
firas_status_t firas_model_create(const firas_scenario_t *sc,
                                  firas_model_t **out);
/** Frees a model (NULL is a no-op); every data made from it must be gone. */
void firas_model_destroy(firas_model_t *model);
/** Number of joints n (0 for NULL). Does not allocate. */
int firas_model_num_joints(const firas_model_t *model);

/**
 * Allocates a workspace for `model` (which must outlive it), at q = 0.
 * *out is owned by the caller (firas_data_destroy); one per thread.
 * @return FIRAS_OK; FIRAS_ERR_INVALID_ARG (NULL pointer); FIRAS_ERR_NOMEM
 *         (*out is then NULL).
 */
firas_status_t firas_data_create(const firas_model_t *model,
                                 firas_data_t **out);
/** Frees a workspace (NULL is a no-op). */
void firas_data_destroy(firas_data_t *data);

/*
 * The functions below do not allocate. Each returns FIRAS_OK, or
 * FIRAS_ERR_INVALID_ARG for a NULL pointer (where one is required) or a
 * link index outside 0..n-1, leaving its outputs untouched. Array
 * arguments hold n (or 3 x n, n x n) values, n = firas_model_num_joints.
 */

/**
 * Forward kinematics of every link frame at q (n values, rad or m), kept
 * in data for the functions that follow.
 * @return also FIRAS_ERR_SIZE if data was made for another model.
 */
firas_status_t firas_fk(const firas_model_t *model, firas_data_t *data,
                        const double *q);

/** Link frame `link` in the world at the last firas_fk: R (3x3
 *  row-major), origin p (m); either may be NULL. */
firas_status_t firas_link_pose(const firas_model_t *model,
                               const firas_data_t *data, int link,
                               double R[9], double p[3]);

/** World position (m) of a point given in the frame of `link` (m). */
firas_status_t firas_point_position(const firas_model_t *model,
                                    const firas_data_t *data, int link,
                                    const double p_link[3], double p_world[3]);

/**
 * Linear Jacobian J (3 x n, row-major, m/rad or m/m) of a point fixed on
 * `link`, given in that link's frame (m). Columns of joints after `link`
 * are 0.
 */
firas_status_t firas_point_jacobian(const firas_model_t *model,
                                    const firas_data_t *data, int link,
                                    const double p_link[3], double *J);

/** Angular Jacobian Jw (3 x n, row-major, rad/s per rad/s; prismatic
 *  columns 0) of `link`. */
firas_status_t firas_link_angular_jacobian(const firas_model_t *model,
                                           const firas_data_t *data, int link,
                                           double *Jw);

/** Tool point position x (m, world) and its Jacobian J (3 x n, row-major;
 *  may be NULL). */
firas_status_t firas_tool(const firas_model_t *model, const firas_data_t *data,
                          double x[3], double *J);

/**
 * Gravity compensation F_g (n values, N.m or N): the joint torques that
 * cancel gravity, F_g = -sum_i m_i J_ci' g. Uses data's scratch space.
 */
firas_status_t firas_gravity_torque(const firas_model_t *model,
                                    firas_data_t *data, double *tau_g);

/** Joint-space mass matrix M(q) (n x n row-major, kg.m^2 / kg, symmetric
 *  positive definite). Uses data's scratch space. */
firas_status_t firas_mass_matrix(const firas_model_t *model,
                                 firas_data_t *data, double *M);

/** Kinetic energy *T = 1/2 qd' M qd (J) at the current configuration, qd
 *  in rad/s or m/s. Uses data's scratch space. */
firas_status_t firas_kinetic_energy(const firas_model_t *model,
                                    firas_data_t *data, const double *qd,
                                    double *T);

/** Gravity potential *U = -sum_i m_i g . c_i (J, zero at the world
 *  origin). */
firas_status_t firas_potential_energy(const firas_model_t *model,
                                      const firas_data_t *data, double *U);

/**
 * Whether the tool point moves in a plane only, at the configuration of the
 * last firas_fk(): the smallest eigenvalue of J J' (J the tool point's
 * Jacobian) at most 1e-9 of its trace, as for a planar arm. `normal`
 * receives that eigenvalue's unit eigenvector (the plane's normal when
 * *planar; its largest component made positive). Does not allocate.
 * @return FIRAS_OK; FIRAS_ERR_INVALID_ARG (a NULL pointer); the
 *         kinematics' codes.
 */
firas_status_t firas_tool_plane(const firas_model_t *model,
                                const firas_data_t *data, int *planar,
                                double normal[3]);

/** firas_attitude_check()'s verdict and the ranks it came from. */
typedef struct {
  int holds;     /**< 1: the arm can hold the attitude at this q */
  int needed;    /**< rotations needed beyond the tool point: 2 AXIS, 3 FRAME */
  int extra;     /**< rank [J; P J_w] - rank J at this q */
  int tool_rank; /**< rank J */
  int on_cone;   /**< AXIS with extra 1 and one rotation axis: direction on its cone */
} firas_attitude_rank_t;

/**
 * Whether the arm can hold an attitude of its tool frame (the last link's)
 * while its tool point goes where it is sent, judged at the configuration
 * of the last firas_fk() (local: a rank at that q, not a reachability
 * proof). The same function for every level: execution drops an EXEC_TASK
 * it says no to, strategic refuses the ACTION.
 *
 * With J the tool point's Jacobian (3 x n) and J_w the tool frame's
 * angular Jacobian, the attitude needs rotations of the tool frame that
 * leave the tool point alone: P J_w restricted to the null space of J,
 * P = the two unit directions orthogonal to a = R tool_axis (AXIS: turning
 * about a itself does not move the axis) or the identity (FRAME). Their
 * number is
 *     extra = rank [J / |J|_F; P J_w] - rank J
 * (singular values above 1e-6 of the largest; J scaled to unit Frobenius
 * norm so that metres and radians weigh alike), and the arm holds
 *  - FRAME when extra = 3;
 *  - AXIS when extra = 2, or when extra = 1 and the rotations available
 *    with the tool point fixed, W = J_w N (N: null space of J), are the one
 *    axis w (rank W = 1) and `direction` lies on the cone the tool axis
 *    sweeps about w: |d.w - a.w| <= 1e-6. This is the planar case: Theta
 *    4 (every joint about y) turns its axis about y only, so the plain
 *    rank refuses every axis (extra 1 < 2), while an axis in the arm's
 *    plane toward a direction in that plane is held; a direction with a y
 *    component the axis does not have is refused.
 * A FRAME on a planar arm is always refused; so is anything at a q where
 * the rank drops (a singularity), which the caller sees in `out`.
 * Does not allocate (fixed-size Eigen SVDs; ~15 us with the fk for RAM's 6
 * joints, ~7 us for Theta 4).
 *
 * @param kind       FIRAS_ATTITUDE_AXIS or FIRAS_ATTITUDE_FRAME
 *                   (FIRAS_ATTITUDE_NONE: always held, out->needed 0)
 * @param tool_axis  AXIS: the axis in the tool frame (non-zero, normalised
 *                   here); unused (may be NULL) otherwise
 * @param direction  AXIS: the world direction it is drawn to (non-zero,
 *                   normalised here); unused (may be NULL) otherwise
 * @param out        receives the verdict and the ranks
 * @param why        when not held, one line (< 220 characters) such as
 *                   "attitude AXIS needs 2 tool frame rotations beyond the
 *                   tool point, the arm has 1 at this q (rank 3, tool point
 *                   2); direction [0 1 0] is off the cone its axis sweeps
 *                   about [0 1 0]"; may be NULL (len 0)
 * @return FIRAS_OK (the verdict is in out->holds); FIRAS_ERR_INVALID_ARG
 *         (NULL model, data or out; an unknown kind; a NULL or zero vector
 *         for AXIS); FIRAS_ERR_NONFINITE (a non-finite vector).
 */
firas_status_t firas_attitude_check(const firas_model_t *model,
                                    const firas_data_t *data,
                                    firas_attitude_kind_t kind,
                                    const double tool_axis[3],
                                    const double direction[3],
                                    firas_attitude_rank_t *out, char *why,
                                    size_t len);

#ifdef __cplusplus
}
#endif
#endif
