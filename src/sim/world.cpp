// The Bullet world behind World. Two btMultiBody fighters with fixed bases; bone i is link
// i; bone 0 (the pelvis) slides on a prismatic joint: the rail. The crouch moves a
// fighter's fixed base up and down (kinematically, crouch.h) before each substep.
//
// Determinism (DESIGN.md): every frame starts with resetCaches(), which load() also calls,
// so a World that ran for an hour and one built a moment ago compute the same frame from
// the same state. It recomputes link transforms from the joint coordinates, drops every
// overlapping pair with its contact manifold (no warm start carries over from the last
// frame), and refreshes the AABBs. The broadphase is btSimpleBroadphase, whose pair set
// depends only on the current AABBs (a dbvt keeps history in its fattened leaves), and
// m_deterministicOverlappingPairs sorts the pairs before they are processed.

#include "kumite/sim/world.h"

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <algorithm>
#include <btBulletDynamicsCommon.h>
#include <cmath>
#include <stdexcept>
#include <string>

#include "actuators.h"
#include "joint_space.h"
#include "kumite/sim/arm_hits.h"
#include "kumite/sim/crouch.h"
#include "kumite/sim/scoring.h"

namespace kumite {
namespace {

btVector3 bt(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
Eigen::Vector3d eig(const btVector3& v) { return {v.x(), v.y(), v.z()}; }
Eigen::Quaterniond eig(const btQuaternion& q) { return {q.w(), q.x(), q.y(), q.z()}; }

// Collider user index: fighter * kBoneSlots + bone.
constexpr int kBoneSlots = 64;

// Broadphase groups of WorldDef::needed_pairs_only (Bullet keeps the low bits for its own).
constexpr int kArmGroup = 1 << 8;
constexpr int kTrunkGroup = 1 << 9;
// Ray casts come as DefaultFilter: every mask keeps it, so rayCast sees every shape.
constexpr int kRayMask = btBroadphaseProxy::DefaultFilter;

// Velocities recorded at the start of a substep, for closing speeds at impact.
struct BodyVel {
  Eigen::Vector3d com, linear, angular;
};

}  // namespace

struct World::Impl {
  const Model& model;
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btSimpleBroadphase broadphase{64};
  btMultiBodyConstraintSolver solver;
  btMultiBodyDynamicsWorld world{&dispatcher, &broadphase, &solver, &config};
  std::vector<std::unique_ptr<btCollisionShape>> shapes;  // one per bone, shared by both fighters
  std::array<std::unique_ptr<btMultiBody>, 2> bodies;
  std::array<std::vector<std::unique_ptr<btMultiBodyLinkCollider>>, 2> colliders;
  btAlignedObjectArray<btQuaternion> scratch_q;
  btAlignedObjectArray<btVector3> scratch_m;
  mutable btAlignedObjectArray<btVector3> link_omega, link_vel;  // scratch of computeLinkVelocities
  std::array<detail::JointSpace, 2> joint_space;
  std::vector<detail::BoneFrame> frames;   // scratch of updateJointSpace
  std::vector<detail::JointDrive> drives;  // scratch of applyActuators
  MatchState book;                         // the non-physics part of the state: frame, result, actions, hands, score
  // The track fighter (-1: none) is out of the dynamics: its multibody only computes its
  // links' transforms and velocities from the track, and kinematic copies of its bones (the
  // obstacles) stand in its place in the collision world.
  int track_fighter;
  std::vector<std::unique_ptr<btRigidBody>> obstacles;
  std::shared_ptr<const FighterTrack> track;
  int recording = -1;  // fighter being recorded, -1: none
  FighterTrack recorded;
  FighterState coords_scratch;  // a track entry on its way into or out of Bullet
  // The track fighter placed at each entry of the track: what placeTrackFighter() computes
  // there (its links' transforms and velocities, the obstacles' transforms) is the same for
  // every rollout that follows the track, so each entry is computed once per track and copied
  // after that (bit for bit what computing it again gives).
  struct Placement {
    bool done = false;
    std::vector<btTransform> link, before;       // colliders' world transforms; obstacles' interpolation transforms
    btAlignedObjectArray<btVector3> omega, vel;  // compTreeLinkVelocities at the entry
  };
  std::vector<Placement> placements;  // per track entry
  const Placement* placed = nullptr;  // the placement the track fighter is at (null: its multibody's own, computed)

  bool needed_pairs_only;
  // The bones that take arm hits (upper arms, forearms), and their velocities at the start
  // of the substep per fighter (scratch, in the order of arm_bones).
  std::vector<int> arm_bones;
  std::array<std::vector<BodyVel>, 2> arm_pre;

  Impl(const Model& m, const WorldDef& def)
      : model(m),
        joint_space{detail::JointSpace(m), detail::JointSpace(m)},
        frames(m.bones.size()),
        drives(m.bones.size()),
        track_fighter(def.track_fighter),
        needed_pairs_only(def.needed_pairs_only) {
    for (int i = 0; i < static_cast<int>(m.bones.size()); ++i)
      if (takesArmHits(m, i)) arm_bones.push_back(i);
    for (auto& p : arm_pre) p.resize(arm_bones.size());
    world.setGravity(btVector3(0, 0, m.physics.gravity));
    world.getSolverInfo().m_numIterations = m.physics.solver_iterations;
    world.getSolverInfo().m_solverMode &= ~SOLVER_RANDMIZE_ORDER;
    world.getDispatchInfo().m_deterministicOverlappingPairs = true;
    world.getDispatchInfo().m_useContinuous = false;
    for (const auto& b : m.bones) {
      const double half = 0.5 * (b.capsule_to - b.capsule_from).norm();
      switch (b.capsuleAxis()) {
        case 0: shapes.push_back(std::make_unique<btCapsuleShapeX>(b.radius, 2 * half)); break;
        case 1: shapes.push_back(std::make_unique<btCapsuleShape>(b.radius, 2 * half)); break;
        default: shapes.push_back(std::make_unique<btCapsuleShapeZ>(b.radius, 2 * half)); break;
      }
    }
    for (int f = 0; f < 2; ++f) build(f);
  }

  ~Impl() {
    for (auto& o : obstacles) world.removeRigidBody(o.get());
    for (int f = 0; f < 2; ++f) {
      if (f == track_fighter) continue;
      for (auto& c : colliders[static_cast<std::size_t>(f)]) world.removeCollisionObject(c.get());
      world.removeMultiBody(bodies[static_cast<std::size_t>(f)].get());
    }
  }

  void build(int f) {
    const auto fi = static_cast<std::size_t>(f);
    const int n = static_cast<int>(model.bones.size());
    auto mb = std::make_unique<btMultiBody>(n, 0.0, btVector3(0, 0, 0), true, false);
    for (int i = 0; i < n; ++i) {
      const Bone& b = model.bones[static_cast<std::size_t>(i)];
      const btVector3 inertia = bt(b.inertia());
      const btVector3 to_com = bt(b.com());
      if (b.joint == JointType::Rail) {
        mb->setupPrismatic(i, b.mass, inertia, -1, btQuaternion::getIdentity(), btVector3(1, 0, 0), bt(b.pivot), to_com, true);
        continue;
      }
      const Bone& p = model.bones[static_cast<std::size_t>(b.parent)];
      const btVector3 from_parent_com = bt(b.pivot - p.com());
      if (b.joint == JointType::Ball)
        mb->setupSpherical(i, b.mass, inertia, b.parent, btQuaternion::getIdentity(), from_parent_com, to_com, true);
      else
        mb->setupRevolute(i, b.mass, inertia, b.parent, btQuaternion::getIdentity(), bt(b.axis), from_parent_com, to_com, true);
    }
    mb->finalizeMultiDof();
    mb->setLinearDamping(0);
    mb->setAngularDamping(0);
    mb->setUseGyroTerm(false);  // the substep measurements in params.kv were made without it
    mb->setCanSleep(false);
    mb->setHasSelfCollision(true);  // adjacent bones are excluded by disableParentCollision above
    mb->setMaxCoordinateVelocity(model.physics.max_joint_speed);
    const bool simulated = f != track_fighter;
    if (simulated) world.addMultiBody(mb.get());
    for (int i = 0; i < n; ++i) {
      auto c = std::make_unique<btMultiBodyLinkCollider>(mb.get(), i);
      c->setCollisionShape(shapes[static_cast<std::size_t>(i)].get());
      c->setFriction(model.physics.friction);
      c->setActivationState(DISABLE_DEACTIVATION);
      c->setUserIndex(f * kBoneSlots + i);
      if (simulated && needed_pairs_only) {
        const bool arm = isArm(i);
        world.addCollisionObject(c.get(), arm ? kArmGroup : kTrunkGroup,
                                 kRayMask | (arm ? kArmGroup | kTrunkGroup | btBroadphaseProxy::StaticFilter : kArmGroup));
      } else if (simulated) {
        world.addCollisionObject(c.get(), btBroadphaseProxy::DefaultFilter, btBroadphaseProxy::AllFilter);
      }
      mb->getLink(i).m_collider = c.get();
      colliders[fi].push_back(std::move(c));
      if (simulated) continue;
      // Kinematic: the solver treats it as immovable but moving with the track's velocity; the
      // filter keeps obstacle pairs out.
      auto o = std::make_unique<btRigidBody>(
          btRigidBody::btRigidBodyConstructionInfo(0, nullptr, shapes[static_cast<std::size_t>(i)].get()));
      o->setFriction(model.physics.friction);
      o->setCollisionFlags(o->getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT);
      o->setActivationState(DISABLE_DEACTIVATION);
      o->setUserIndex(f * kBoneSlots + i);
      world.addRigidBody(
          o.get(), btBroadphaseProxy::StaticFilter,
          needed_pairs_only ? kRayMask | kArmGroup : btBroadphaseProxy::AllFilter ^ btBroadphaseProxy::StaticFilter);
      obstacles.push_back(std::move(o));
    }
    bodies[fi] = std::move(mb);
  }

  // A bone of an arm: a hand or one of its ancestors below the torso.
  bool isArm(int bone) const {
    for (int h : model.hand)
      for (int b = h; b > 0 && b != model.torso; b = model.bones[static_cast<std::size_t>(b)].parent)
        if (b == bone) return true;
    return false;
  }

  // Fighter 0 stands at -d/2 facing +x, fighter 1 at +d/2 facing -x, its base `crouch` m
  // above the floor.
  btTransform baseTransform(int f, double crouch) const {
    const double d = book.start_distance;
    btTransform t;
    t.setIdentity();
    t.setOrigin(btVector3(f == 0 ? -d / 2 : d / 2, 0, crouch));
    t.setRotation(f == 0 ? btQuaternion::getIdentity() : btQuaternion(btVector3(0, 0, 1), SIMD_PI));
    return t;
  }

  // `update_links` false: the joint coordinates only, without Bullet's per-link frames (the
  // track fighter placed from the cache, whose frames come from there).
  void setPhysics(int f, const FighterState& s, bool update_links = true) {
    btMultiBody& mb = *bodies[static_cast<std::size_t>(f)];
    auto setPos = [&](int link, const double* q, int n) {
      if (!update_links)
        for (int i = 0; i < n; ++i) mb.getLink(link).m_jointPos[i] = q[i];
      else if (n == 1)
        mb.setJointPos(link, q[0]);
      else
        mb.setJointPosMultiDof(link, q);
    };
    const btTransform base = baseTransform(f, s.crouch_pos);
    mb.setBasePos(base.getOrigin());
    mb.setWorldToBaseRot(base.getRotation().inverse());
    mb.setBaseVel(btVector3(0, 0, 0));
    mb.setBaseOmega(btVector3(0, 0, 0));
    std::size_t k = 0, v = 0;
    for (std::size_t i = 0; i < model.bones.size(); ++i) {
      const Bone& b = model.bones[i];
      const int link = static_cast<int>(i);
      if (b.joint == JointType::Rail) {
        setPos(link, &s.rail_pos, 1);
        mb.setJointVel(link, s.rail_vel);
      } else if (b.joint == JointType::Ball) {
        setPos(link, &s.joint_pos[k], 4);
        mb.setJointVelMultiDof(link, &s.joint_vel[v]);
        k += 4;
        v += 3;
      } else {
        setPos(link, &s.joint_pos[k], 1);
        mb.setJointVel(link, s.joint_vel[v]);
        k += 1;
        v += 1;
      }
    }
  }

  void getPhysics(int f, FighterState& s) const {
    const btMultiBody& mb = *bodies[static_cast<std::size_t>(f)];
    s.joint_pos.clear();
    s.joint_vel.clear();
    for (std::size_t i = 0; i < model.bones.size(); ++i) {
      const Bone& b = model.bones[i];
      const int link = static_cast<int>(i);
      if (b.joint == JointType::Rail) {
        s.rail_pos = mb.getJointPos(link);
        s.rail_vel = mb.getJointVel(link);
        continue;
      }
      const int np = b.joint == JointType::Ball ? 4 : 1;
      const btScalar* p = mb.getJointPosMultiDof(link);
      const btScalar* w = mb.getJointVelMultiDof(link);
      s.joint_pos.insert(s.joint_pos.end(), p, p + np);
      s.joint_vel.insert(s.joint_vel.end(), w, w + actuatedDof(b.joint));
    }
  }

  // Doubles per track entry.
  int trackStride() const { return 3 + model.jointCoordCount() + kActuatedDof; }

  // Appends fighter `f`'s physics to the recording.
  void recordEntry(int f) {
    getPhysics(f, coords_scratch);
    std::vector<double>& c = recorded.coords;
    c.push_back(coords_scratch.rail_pos);
    c.push_back(coords_scratch.rail_vel);
    c.push_back(book.fighters[static_cast<std::size_t>(f)].crouch_pos);
    c.insert(c.end(), coords_scratch.joint_pos.begin(), coords_scratch.joint_pos.end());
    c.insert(c.end(), coords_scratch.joint_vel.begin(), coords_scratch.joint_vel.end());
  }

  // Puts the track fighter where the track has it at substep `substep` of the current frame,
  // and the obstacles with it. Without a track it stays where it is.
  void followEntry(int substep) {
    if (!track || track->entries() == 0) {
      placed = nullptr;
      placeTrackFighter();
      return;
    }
    const long k = (static_cast<long>(book.frame) - static_cast<long>(track->first_frame)) * track->substeps + substep;
    const long e = std::clamp<long>(k, 0, track->entries() - 1);
    const double* c = track->coords.data() + e * track->stride;
    const auto np = static_cast<std::size_t>(model.jointCoordCount());
    coords_scratch.rail_pos = c[0];
    coords_scratch.rail_vel = c[1];
    coords_scratch.crouch_pos = c[2];
    coords_scratch.joint_pos.assign(c + 3, c + 3 + np);
    coords_scratch.joint_vel.assign(c + 3 + np, c + 3 + np + kActuatedDof);
    Placement& p = placements[static_cast<std::size_t>(e)];
    setPhysics(track_fighter, coords_scratch, !p.done);
    const auto& links = colliders[static_cast<std::size_t>(track_fighter)];
    if (p.done) {
      for (std::size_t i = 0; i < obstacles.size(); ++i) {
        links[i]->setWorldTransform(p.link[i]);
        obstacles[i]->setWorldTransform(p.link[i]);
        obstacles[i]->setInterpolationWorldTransform(p.before[i]);
      }
      placed = &p;
      return;
    }
    placed = nullptr;
    placeTrackFighter();
    p.link.resize(obstacles.size());
    p.before.resize(obstacles.size());
    for (std::size_t i = 0; i < obstacles.size(); ++i) {
      p.link[i] = links[i]->getWorldTransform();
      p.before[i] = obstacles[i]->getInterpolationWorldTransform();
    }
    p.omega = link_omega;  // placeTrackFighter() left the track fighter's velocities there
    p.vel = link_vel;
    p.done = true;  // placed stays null: the multibody's own frames are current
  }

  // The track fighter's links and obstacles at its current joint coordinates.
  void placeTrackFighter() {
    btMultiBody& mb = *bodies[static_cast<std::size_t>(track_fighter)];
    mb.forwardKinematics(scratch_q, scratch_m);
    mb.updateCollisionObjectWorldTransforms(scratch_q, scratch_m);
    const auto& links = colliders[static_cast<std::size_t>(track_fighter)];
    computeLinkVelocities(track_fighter);
    // Bullet takes a kinematic body's velocity from its interpolation transform to its world
    // transform over the step: put the former where the track's velocity comes from.
    const double h = model.paper.dt / model.physics.substeps;
    for (std::size_t i = 0; i < obstacles.size(); ++i) {
      const btTransform& t = links[i]->getWorldTransform();
      const BodyVel v = linkVelocity(track_fighter, static_cast<int>(i));
      btTransform before;
      btTransformUtil::integrateTransform(t, -bt(v.linear), -bt(v.angular), h, before);
      obstacles[i]->setWorldTransform(t);
      obstacles[i]->setInterpolationWorldTransform(before);
    }
  }

  // `place_track`: also place the track fighter at its current coordinates (step() places it
  // from the track right after, so it skips this).
  void resetCaches(bool place_track = true) {
    for (int f = 0; f < 2; ++f) {
      btMultiBody& mb = *bodies[static_cast<std::size_t>(f)];
      mb.clearForcesAndTorques();
      mb.clearConstraintForces();
      if (f == track_fighter) {
        if (place_track) {
          placed = nullptr;
          placeTrackFighter();
        }
        continue;
      }
      mb.forwardKinematics(scratch_q, scratch_m);
      mb.updateCollisionObjectWorldTransforms(scratch_q, scratch_m);
    }
    btOverlappingPairCache* cache = broadphase.getOverlappingPairCache();
    btBroadphasePairArray& pairs = cache->getOverlappingPairArray();
    while (pairs.size() > 0) {
      btBroadphasePair& p = pairs[pairs.size() - 1];
      cache->removeOverlappingPair(p.m_pProxy0, p.m_pProxy1, &dispatcher);
    }
    world.updateAabbs();
  }

  // Moves simulated fighter `f`'s base by the crouch rule for one substep of `h` seconds
  // under its action's command; its links and colliders go with it.
  void stepCrouchOf(int f, double h) {
    FighterState& fs = book.fighters[static_cast<std::size_t>(f)];
    const CrouchMotion m = stepCrouch(model.crouch, {fs.crouch_pos, fs.crouch_vel}, fs.action.crouchFraction(), h);
    fs.crouch_vel = m.vel;
    if (m.pos == fs.crouch_pos) return;
    fs.crouch_pos = m.pos;
    btMultiBody& mb = *bodies[static_cast<std::size_t>(f)];
    mb.setBasePos(baseTransform(f, m.pos).getOrigin());
    mb.forwardKinematics(scratch_q, scratch_m);
    mb.updateCollisionObjectWorldTransforms(scratch_q, scratch_m);
  }

  // Fighter `f`'s mass matrix and gravity from its bones' frames now. Once per frame: the
  // configuration moves little within one, and the drives only need M to be close.
  void updateJointSpace(int f) {
    const auto fi = static_cast<std::size_t>(f);
    for (std::size_t i = 0; i < model.bones.size(); ++i) {
      const btTransform& t = colliders[fi][i]->getWorldTransform();
      detail::BoneFrame& fr = frames[i];
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) fr.rotation(r, c) = t.getBasis()[r][c];
      fr.com = eig(t.getOrigin());
      fr.pivot = fr.com - fr.rotation * model.bones[i].com();
    }
    joint_space[fi].update(frames, Eigen::Vector3d(0, 0, model.physics.gravity));
  }

  // Drives of fighter `f` for one substep, solved implicitly in its joint space.
  void applyActuators(int f, const Action& a, double h) {
    const auto fi = static_cast<std::size_t>(f);
    btMultiBody& mb = *bodies[fi];
    mb.clearForcesAndTorques();
    for (std::size_t i = 0; i < model.bones.size(); ++i) {
      const Bone& b = model.bones[i];
      const int link = static_cast<int>(i);
      if (b.joint == JointType::Rail) {
        drives[i] = detail::railDrive(model.rail, mb.getJointPos(link), mb.getJointVel(link), a.railFraction(), h);
      } else if (b.joint == JointType::Ball) {
        const btScalar* p = mb.getJointPosMultiDof(link);
        const btScalar* w = mb.getJointVelMultiDof(link);
        const Eigen::Quaterniond q(p[3], p[0], p[1], p[2]);
        const Eigen::Vector3d target(a.targetRadians(b.first_dof), a.targetRadians(b.first_dof + 1),
                                     a.targetRadians(b.first_dof + 2));
        drives[i] = detail::ballDrive(b, model.physics, q, Eigen::Vector3d(w[0], w[1], w[2]), target, h);
      } else {
        drives[i] =
            detail::hingeDrive(b, model.physics, mb.getJointPos(link), mb.getJointVel(link), a.targetRadians(b.first_dof), h);
      }
      // A weakened arm's muscles give less (arm_hits.h); the joint limits stay as they are.
      if (b.joint != JointType::Rail) drives[i].muscle_max *= torqueScale(model, book.fighters[fi], link, book.frame);
    }
    detail::JointSpace& js = joint_space[fi];
    const detail::CoordVector& tau = js.solve(drives);
    for (std::size_t i = 0; i < model.bones.size(); ++i) {
      const int link = static_cast<int>(i);
      const int o = js.offset(link);
      for (int d = 0; d < drives[i].dofs; ++d) mb.addJointTorqueMultiDof(link, d, tau[o + d]);
    }
  }

  // Every link's velocity of fighter `f`, in link frames, into the scratch arrays (one pass
  // over the tree serves all the bones asked for afterwards).
  void computeLinkVelocities(int f) const {
    if (f == track_fighter && placed) {
      // Placed from the cache: the multibody's own link frames were not updated.
      link_omega = placed->omega;
      link_vel = placed->vel;
      return;
    }
    const btMultiBody& mb = *bodies[static_cast<std::size_t>(f)];
    link_omega.resize(mb.getNumLinks() + 1);
    link_vel.resize(mb.getNumLinks() + 1);
    mb.compTreeLinkVelocities(&link_omega[0], &link_vel[0]);
  }

  // `bone`'s velocity in world coordinates from the last computeLinkVelocities(f).
  BodyVel linkVelocity(int f, int bone) const {
    const btMultiBodyLinkCollider& c = *colliders[static_cast<std::size_t>(f)][static_cast<std::size_t>(bone)];
    const btMatrix3x3& R = c.getWorldTransform().getBasis();
    return {eig(c.getWorldTransform().getOrigin()), eig(R * link_vel[bone + 1]), eig(R * link_omega[bone + 1])};
  }

  BodyVel bodyVel(int f, int bone) const {
    computeLinkVelocities(f);
    return linkVelocity(f, bone);
  }

  static void decode(const btCollisionObject* o, int& f, int& bone) {
    const int u = o->getUserIndex();
    f = u / kBoneSlots;
    bone = u % kBoneSlots;
  }

  Capsule capsule(int f, int bone) const {
    const Bone& b = model.bones[static_cast<std::size_t>(bone)];
    const btTransform& t = colliders[static_cast<std::size_t>(f)][static_cast<std::size_t>(bone)]->getWorldTransform();
    // The collider sits at the COM with the bone frame's orientation.
    return {eig(t * bt(b.capsule_from - b.com())), eig(t * bt(b.capsule_to - b.com())), b.radius};
  }

  // Farther than the separation distance from both of the opponent's targets? Measured on
  // the capsules themselves: Bullet drops contact points long before that distance.
  bool separated(int f, int hand) const {
    const Capsule h = capsule(f, model.hand[static_cast<std::size_t>(hand)]);
    for (int target : {model.head, model.torso})
      if (capsuleDistance(h, capsule(1 - f, target)) <= model.score.separation_distance) return false;
    return true;
  }

  HitTarget targetOf(int bone) const {
    if (bone == model.head) return HitTarget::Head;
    if (bone == model.torso) return HitTarget::Chest;
    return HitTarget::None;
  }

  int handOf(int bone) const {
    if (bone == model.hand[0]) return 0;
    if (bone == model.hand[1]) return 1;
    return -1;
  }

  // The velocities of the bones that take arm hits, before a substep, from the last
  // computeLinkVelocities(f).
  void recordArmVelocities(int f) {
    auto& p = arm_pre[static_cast<std::size_t>(f)];
    for (std::size_t i = 0; i < arm_bones.size(); ++i) p[i] = linkVelocity(f, arm_bones[i]);
  }

  // Calls visit(f, hand, bone, closing, advance) for every contact point within contact
  // distance between a hand of fighter f and a bone of the other fighter that struck(bone)
  // accepts; closing is the speed at which the hand approached that bone at the point, from
  // the velocities before the substep (hand_vel(f, hand), bone_vel(other, bone)), when the
  // impact had not yet been resolved by the solver; advance is how much of it is the hand's
  // own motion minus the bone's (positive: the hand moved in more than the bone moved to
  // meet it). Scoring hits, arm hits and blocks measure it the same way.
  template <class Struck, class HandVel, class BoneVel, class Visit>
  void forEachHandContact(Struck struck, HandVel hand_vel, BoneVel bone_vel, Visit visit) {
    const int nm = dispatcher.getNumManifolds();
    for (int m = 0; m < nm; ++m) {
      const btPersistentManifold* man = dispatcher.getManifoldByIndexInternal(m);
      int f0, b0, f1, b1;
      decode(man->getBody0(), f0, b0);
      decode(man->getBody1(), f1, b1);
      if (f0 == f1) continue;
      // Orient as (hand of f, struck bone of the other).
      bool hand_is_0 = true;
      int f = f0, hb = b0, sb = b1;
      if (handOf(b0) < 0 || !struck(b1)) {
        hand_is_0 = false;
        f = f1;
        hb = b1;
        sb = b0;
      }
      const int hand = handOf(hb);
      if (hand < 0 || !struck(sb)) continue;
      const BodyVel& vh = hand_vel(f, hand);
      const BodyVel& vs = bone_vel(1 - f, sb);
      for (int p = 0; p < man->getNumContacts(); ++p) {
        const btManifoldPoint& pt = man->getContactPoint(p);
        if (pt.getDistance() > model.score.contact_distance) continue;
        const Eigen::Vector3d point = eig(hand_is_0 ? pt.getPositionWorldOnA() : pt.getPositionWorldOnB());
        const Eigen::Vector3d v_hand = vh.linear + vh.angular.cross(point - vh.com);
        const Eigen::Vector3d v_struck = vs.linear + vs.angular.cross(point - vs.com);
        // m_normalWorldOnB points from body 1 towards body 0.
        const Eigen::Vector3d towards_struck = hand_is_0 ? -eig(pt.m_normalWorldOnB) : eig(pt.m_normalWorldOnB);
        visit(f, hand, sb, (v_hand - v_struck).dot(towards_struck), (v_hand + v_struck).dot(towards_struck));
      }
    }
  }

  // After a substep, a hand of one fighter touching an arm of the other (arm_hits.h):
  // - on an upper arm or forearm, closing at ArmHitParams::speed_min or faster, it weakens
  //   that arm (the state's arm_weak_until);
  // - on any arm bone, the hand included, closing at block_speed_min or faster, it has been
  //   blocked (its last_blocked_frame); when two hands meet, the one that moved in more.
  // No points, no events. `pre` as in scoreContacts.
  void armContacts(const std::array<std::array<BodyVel, 4>, 2>& pre) {
    const bool weakening = model.arm_hit.frames > 0, blocking = model.arm_hit.block_speed_min > 0;
    if (!weakening && !blocking) return;
    // A contact counts when any of its points closes fast enough; counting it twice in one
    // frame is the same as once.
    forEachHandContact(
        [&](int bone) { return armOf(model, bone) >= 0; },
        [&](int f, int hand) -> const BodyVel& { return pre[static_cast<std::size_t>(f)][static_cast<std::size_t>(hand)]; },
        [&](int f, int bone) -> const BodyVel& {
          if (const int hand = handOf(bone); hand >= 0) return pre[static_cast<std::size_t>(f)][static_cast<std::size_t>(hand)];
          const auto slot = static_cast<std::size_t>(std::find(arm_bones.begin(), arm_bones.end(), bone) - arm_bones.begin());
          return arm_pre[static_cast<std::size_t>(f)][slot];
        },
        [&](int f, int hand, int bone, double closing, double advance) {
          FighterState& struck = book.fighters[static_cast<std::size_t>(1 - f)];
          if (weakening && takesArmHits(model, bone) && hardArmHit(model.arm_hit, closing))
            weakenArm(model.arm_hit, struck, armOf(model, bone), book.frame);
          if (blocking && closing >= model.arm_hit.block_speed_min) {
            // When two hands meet, the one that moved in more struck the other: it is blocked.
            const int other = handOf(bone);
            const bool first = other < 0 || advance >= 0;
            const int striker = first ? f : 1 - f, striking_hand = first ? hand : other;
            book.fighters[static_cast<std::size_t>(striker)].hands[static_cast<std::size_t>(striking_hand)].last_blocked_frame =
                static_cast<std::int32_t>(book.frame);
          }
        });
  }

  // After a substep: start and end hand contacts, score hits. `pre` holds each fighter's
  // hand and target velocities from before the substep.
  void scoreContacts(const std::array<std::array<BodyVel, 4>, 2>& pre, FrameEvents& ev) {
    struct Touch {
      bool touching = false;  // some contact point within contact distance
      double closing = 0;
      HitTarget target = HitTarget::None;
    };
    std::array<std::array<Touch, 2>, 2> touch{};
    forEachHandContact(
        [&](int bone) { return targetOf(bone) != HitTarget::None; },
        [&](int f, int hand) -> const BodyVel& { return pre[static_cast<std::size_t>(f)][static_cast<std::size_t>(hand)]; },
        [&](int f, int bone) -> const BodyVel& {
          return pre[static_cast<std::size_t>(f)][targetOf(bone) == HitTarget::Head ? 2u : 3u];
        },
        [&](int f, int hand, int bone, double closing, double) {
          Touch& t = touch[static_cast<std::size_t>(f)][static_cast<std::size_t>(hand)];
          t.touching = true;
          if (closing > t.closing || t.target == HitTarget::None) {
            t.closing = std::max(closing, t.closing);
            t.target = targetOf(bone);
          }
        });
    for (std::size_t f = 0; f < 2; ++f) {
      FighterState& fs = book.fighters[f];
      for (std::size_t h = 0; h < 2; ++h) {
        HandState& hs = fs.hands[h];
        const Touch& t = touch[f][h];
        if (!hs.touching && t.touching) {
          hs.touching = true;
          const std::int32_t last =
              recoveryStart(model.score, {fs.hands[0].last_hit_frame, fs.hands[1].last_hit_frame}, static_cast<int>(h));
          const int since = last < 0 ? -1 : static_cast<int>(static_cast<std::int64_t>(book.frame) - last);
          const int points = hitPoints(model.score, t.closing, since);
          if (points > 0) {
            fs.score += points;
            fs.hits = static_cast<std::uint16_t>(std::min(0xffff, fs.hits + 1));
            hs.last_hit_frame = static_cast<std::int32_t>(book.frame);
            hs.last_hit_points = static_cast<std::uint8_t>(points);
            hs.last_hit_target = t.target;
            ev.hits.push_back(Hit{static_cast<int>(f), static_cast<int>(h), t.target, t.closing, points, book.frame});
          }
        } else if (hs.touching && !t.touching && separated(static_cast<int>(f), static_cast<int>(h))) {
          hs.touching = false;
        }
      }
    }
  }
};

World::World(const Model& model, int track_fighter) : World(model, WorldDef{track_fighter, false}) {}

World::World(const Model& model, const WorldDef& def) : model_(model) {
  if (def.track_fighter < -1 || def.track_fighter > 1)
    throw std::invalid_argument("World: track fighter must be 0, 1 or -1, got " + std::to_string(def.track_fighter));
  if (def.needed_pairs_only && def.track_fighter < 0)
    throw std::invalid_argument("World: needed_pairs_only needs a track fighter");
  impl_ = std::make_unique<Impl>(model, def);
  load(initialState(model));
}

World::~World() = default;

void World::load(const MatchState& state) {
  impl_->book = state;
  for (int f = 0; f < 2; ++f) impl_->setPhysics(f, state.fighters[static_cast<std::size_t>(f)]);
  impl_->resetCaches();
}

MatchState World::save() const {
  MatchState s = impl_->book;
  for (int f = 0; f < 2; ++f) impl_->getPhysics(f, s.fighters[static_cast<std::size_t>(f)]);
  return s;
}

FrameEvents World::step(const Action& a, const Action& b) {
  FrameEvents ev;
  Impl& w = *impl_;
  if (w.book.result != MatchResult::Running) return ev;
  w.resetCaches(false);
  w.book.fighters[0].action = a;
  w.book.fighters[1].action = b;
  const int n = model_.physics.substeps;
  const double h = model_.paper.dt / n;
  const int tf = w.track_fighter;
  for (int f = 0; f < 2; ++f)
    if (f != tf) w.updateJointSpace(f);
  for (int s = 0; s < n; ++s) {
    if (tf >= 0) w.followEntry(s);
    for (int f = 0; f < 2; ++f)
      if (f != tf) w.stepCrouchOf(f, h);
    std::array<std::array<BodyVel, 4>, 2> pre;
    for (int f = 0; f < 2; ++f) {
      auto& p = pre[static_cast<std::size_t>(f)];
      w.computeLinkVelocities(f);
      p[0] = w.linkVelocity(f, model_.hand[0]);
      p[1] = w.linkVelocity(f, model_.hand[1]);
      p[2] = w.linkVelocity(f, model_.head);
      p[3] = w.linkVelocity(f, model_.torso);
      w.recordArmVelocities(f);
    }
    if (tf != 0) w.applyActuators(0, a, h);
    if (tf != 1) w.applyActuators(1, b, h);
    w.world.stepSimulation(h, 0, h);
    w.scoreContacts(pre, ev);
    w.armContacts(pre);
    if (w.recording >= 0) w.recordEntry(w.recording);
  }
  if (tf >= 0) w.followEntry(n);
  w.book.frame += 1;
  ev.stepped = true;
  w.book.result = decideResult(model_.score, w.book.fighters[0].score, w.book.fighters[1].score);
  ev.match_over = w.book.result != MatchResult::Running;
  return ev;
}

void World::recordTrack(int f) {
  if (f != 0 && f != 1) throw std::invalid_argument("World::recordTrack: fighter must be 0 or 1, got " + std::to_string(f));
  Impl& w = *impl_;
  w.recording = f;
  w.recorded = FighterTrack{};
  w.recorded.fighter = f;
  w.recorded.substeps = model_.physics.substeps;
  w.recorded.first_frame = w.book.frame;
  w.recorded.stride = w.trackStride();
  w.recordEntry(f);
}

FighterTrack World::takeTrack() {
  impl_->recording = -1;
  return std::move(impl_->recorded);
}

void World::followTrack(std::shared_ptr<const FighterTrack> track) {
  Impl& w = *impl_;
  if (track) {
    if (w.track_fighter < 0)
      throw std::invalid_argument("World::followTrack: this World simulates both fighters (no track fighter)");
    if (track->fighter != w.track_fighter)
      throw std::invalid_argument("World::followTrack: the track is fighter " + std::to_string(track->fighter) +
                                  "'s, this World's track fighter is " + std::to_string(w.track_fighter));
    if (track->substeps != model_.physics.substeps)
      throw std::invalid_argument("World::followTrack: the track has " + std::to_string(track->substeps) +
                                  " substeps per frame, this World steps " + std::to_string(model_.physics.substeps));
    if (track->stride != w.trackStride() || track->coords.size() % static_cast<std::size_t>(w.trackStride()) != 0)
      throw std::invalid_argument("World::followTrack: the track's entries do not fit this model");
  }
  if (w.placed) {
    // The cached placement goes with the old track: compute the current one in place.
    FighterState now;
    w.getPhysics(w.track_fighter, now);
    now.crouch_pos = w.bodies[static_cast<std::size_t>(w.track_fighter)]->getBasePos().z();
    w.setPhysics(w.track_fighter, now);
    w.placed = nullptr;
    w.placeTrackFighter();
  }
  w.track = std::move(track);
  w.placements.resize(w.track ? static_cast<std::size_t>(w.track->entries()) : 0);
  for (auto& p : w.placements) p.done = false;
}

std::uint32_t World::frame() const { return impl_->book.frame; }
MatchResult World::result() const { return impl_->book.result; }
int World::score(int f) const { return impl_->book.fighters[static_cast<std::size_t>(f)].score; }

BonePose World::bonePose(int f, int bone) const {
  const auto& c = *impl_->colliders[static_cast<std::size_t>(f)][static_cast<std::size_t>(bone)];
  const Eigen::Quaterniond q = eig(c.getWorldTransform().getRotation());
  const Eigen::Vector3d com = eig(c.getWorldTransform().getOrigin());
  return {com - q * model_.bones[static_cast<std::size_t>(bone)].com(), q};
}

BoneVelocity World::boneVelocity(int f, int bone) const {
  const BodyVel v = impl_->bodyVel(f, bone);
  return {v.linear, v.angular};
}

Eigen::Vector3d World::boneCenter(int f, int bone) const {
  return eig(impl_->colliders[static_cast<std::size_t>(f)][static_cast<std::size_t>(bone)]->getWorldTransform().getOrigin());
}

Capsule World::boneCapsule(int f, int bone) const { return impl_->capsule(f, bone); }

Eigen::Vector3d World::handPosition(int f, int h) const { return boneCenter(f, model_.hand[static_cast<std::size_t>(h)]); }

double World::railPosition(int f) const { return impl_->bodies[static_cast<std::size_t>(f)]->getJointPos(0); }

double World::crouchPosition(int f) const { return impl_->bodies[static_cast<std::size_t>(f)]->getBasePos().z(); }

Eigen::Vector3d World::pelvisOffset(int f) const { return {railPosition(f), 0, crouchPosition(f)}; }

Eigen::Isometry3d World::fighterFrame(int f) const {
  const btTransform t = impl_->baseTransform(f, 0);
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = eig(t.getRotation()).toRotationMatrix();
  out.translation() = eig(t.getOrigin());
  return out;
}

std::vector<ContactPair> World::contacts() const {
  std::vector<ContactPair> out;
  const int nm = impl_->dispatcher.getNumManifolds();
  for (int m = 0; m < nm; ++m) {
    const btPersistentManifold* man = impl_->dispatcher.getManifoldByIndexInternal(m);
    double best = 1e9;
    for (int p = 0; p < man->getNumContacts(); ++p) best = std::min(best, double(man->getContactPoint(p).getDistance()));
    if (best > 0) continue;
    ContactPair c;
    Impl::decode(man->getBody0(), c.fighter_a, c.bone_a);
    Impl::decode(man->getBody1(), c.fighter_b, c.bone_b);
    c.distance = best;
    out.push_back(c);
  }
  return out;
}

std::optional<RayHit> World::rayCast(const Eigen::Vector3d& from, const Eigen::Vector3d& to) const {
  btCollisionWorld::ClosestRayResultCallback cb(bt(from), bt(to));
  impl_->world.rayTest(bt(from), bt(to), cb);
  if (!cb.hasHit() || cb.m_collisionObject == nullptr) return std::nullopt;
  RayHit hit;
  Impl::decode(cb.m_collisionObject, hit.fighter, hit.bone);
  hit.point = eig(cb.m_hitPointWorld);
  hit.fraction = cb.m_closestHitFraction;
  return hit;
}

double World::maxJointSpeed(int f) const {
  const btMultiBody& mb = *impl_->bodies[static_cast<std::size_t>(f)];
  double m = 0;
  for (int link = 1; link < mb.getNumLinks(); ++link) {  // link 0 is the rail (m/s, not rad/s)
    const btScalar* w = mb.getJointVelMultiDof(link);
    for (int d = 0; d < mb.getLink(link).m_dofCount; ++d) m = std::max(m, std::abs(double(w[d])));
  }
  return m;
}

}  // namespace kumite
