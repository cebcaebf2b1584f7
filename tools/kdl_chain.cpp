// A scenario's arm as a KDL chain (firas/kdl_chain.hpp).
#include "firas/kdl_chain.hpp"

namespace firas {

namespace {
KDL::Frame pose_frame(const firas_pose_t &p)
{
  return KDL::Frame(KDL::Rotation::RPY(p.rpy[0], p.rpy[1], p.rpy[2]),
                    KDL::Vector(p.xyz[0], p.xyz[1], p.xyz[2]));
}
} // namespace

KDL::Chain kdl_chain(const firas_scenario_t &sc)
{
  KDL::Chain chain;
  chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::None), pose_frame(sc.base)));
  for (int i = 0; i < sc.num_joints; i++) {
    const firas_joint_spec_t &j = sc.joints[i];
    chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::None), pose_frame(j.origin)));
    KDL::Joint::JointType type =
        j.type == FIRAS_JOINT_PRISMATIC ? KDL::Joint::TransAxis : KDL::Joint::RotAxis;
    KDL::Joint joint(KDL::Vector::Zero(), KDL::Vector(j.axis[0], j.axis[1], j.axis[2]),
                     type);
    const double *I = j.inertia;
    KDL::RigidBodyInertia inertia(
        j.mass, KDL::Vector(j.com[0], j.com[1], j.com[2]),
        KDL::RotationalInertia(I[0], I[1], I[2], I[3], I[4], I[5]));
    chain.addSegment(KDL::Segment(joint, KDL::Frame::Identity(), inertia));
  }
  chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::None),
                                KDL::Frame(KDL::Vector(sc.tool[0], sc.tool[1], sc.tool[2]))));
  return chain;
}

} // namespace firas
