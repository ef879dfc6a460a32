#include "mrqp/model/data.hpp"

namespace mrqp {

Data::Data(const Model& model) {
  const auto nb = static_cast<std::size_t>(model.numBodies());
  const auto nf = model.frames().size();
  const int nv = model.nv();
  liMi_.assign(nb, SE3());
  oMi_.assign(nb, SE3());
  oMf_.assign(nf, SE3());
  v_.assign(nb, Vector6d::Zero());
  a_.assign(nb, Vector6d::Zero());
  ag_.assign(nb, Vector6d::Zero());
  f_.assign(nb, Vector6d::Zero());
  subtreeMass_.assign(nb, 0.0);
  subtreeMc_.assign(nb, Eigen::Vector3d::Zero());
  worldMass_.assign(nb, 0.0);
  worldH_.assign(nb, Eigen::Vector3d::Zero());
  worldI_.assign(nb, Eigen::Matrix3d::Zero());
  abaIa_.assign(nb, Matrix6d::Zero());
  abaPa_.assign(nb, Vector6d::Zero());
  abaC_.assign(nb, Vector6d::Zero());
  abaU_.assign(nb, Vector6d::Zero());
  abaDinv_.setZero(nv);
  abaUtau_.setZero(nv);
  J_.setZero(6, nv);
  M_.setZero(nv, nv);
  nle_.setZero(nv);
  g_.setZero(nv);
  tau_.setZero(nv);
  qdd_.setZero(nv);
  rhs_.setZero(nv);
  zeroV_.setZero(nv);
  // An LLT's status is unset until its first compute(): assigning one (LLT(n) included) or
  // copying a Data before the first forward dynamics read it (UBSan). Factorizing the
  // identity in place sets it, and sizes the storage, without reading it first.
  llt_.compute(Eigen::MatrixXd::Identity(nv, nv));
  com_.setZero();
  vcom_.setZero();
  acom_.setZero();
  Jcom_.setZero(3, nv);
  // Fixed-base universe frames never move: their placements are set once here.
  for (std::size_t i = 0; i < nf; ++i)
    if (model.frames()[i].body == 0) oMf_[i] = model.frames()[i].placement;
}

}  // namespace mrqp
