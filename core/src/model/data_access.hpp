#pragma once
// Private to the model algorithms: mutable access to Data's workspace.

#include "mrqp/model/data.hpp"

namespace mrqp::detail {

struct DataAccess {
  static std::vector<SE3>& liMi(Data& d) { return d.liMi_; }
  static std::vector<SE3>& oMi(Data& d) { return d.oMi_; }
  static std::vector<SE3>& oMf(Data& d) { return d.oMf_; }
  static std::vector<Vector6d>& v(Data& d) { return d.v_; }
  static std::vector<Vector6d>& a(Data& d) { return d.a_; }
  static std::vector<Vector6d>& ag(Data& d) { return d.ag_; }
  static std::vector<Vector6d>& f(Data& d) { return d.f_; }
  static std::vector<double>& subtreeMass(Data& d) { return d.subtreeMass_; }
  static std::vector<Eigen::Vector3d>& subtreeMc(Data& d) { return d.subtreeMc_; }
  static std::vector<double>& worldMass(Data& d) { return d.worldMass_; }
  static std::vector<Eigen::Vector3d>& worldH(Data& d) { return d.worldH_; }
  static std::vector<Eigen::Matrix3d>& worldI(Data& d) { return d.worldI_; }
  static std::vector<Matrix6d>& abaIa(Data& d) { return d.abaIa_; }
  static std::vector<Vector6d>& abaPa(Data& d) { return d.abaPa_; }
  static std::vector<Vector6d>& abaC(Data& d) { return d.abaC_; }
  static std::vector<Vector6d>& abaU(Data& d) { return d.abaU_; }
  static Eigen::VectorXd& abaDinv(Data& d) { return d.abaDinv_; }
  static Eigen::VectorXd& abaUtau(Data& d) { return d.abaUtau_; }
  static Matrix6Xd& J(Data& d) { return d.J_; }
  static Eigen::MatrixXd& M(Data& d) { return d.M_; }
  static Eigen::VectorXd& nle(Data& d) { return d.nle_; }
  static Eigen::VectorXd& g(Data& d) { return d.g_; }
  static Eigen::VectorXd& tau(Data& d) { return d.tau_; }
  static Eigen::VectorXd& qdd(Data& d) { return d.qdd_; }
  static Eigen::VectorXd& rhs(Data& d) { return d.rhs_; }
  static const Eigen::VectorXd& zeroV(const Data& d) { return d.zeroV_; }
  static Eigen::LLT<Eigen::MatrixXd>& llt(Data& d) { return d.llt_; }
  static Eigen::Vector3d& com(Data& d) { return d.com_; }
  static Eigen::Vector3d& vcom(Data& d) { return d.vcom_; }
  static Eigen::Vector3d& acom(Data& d) { return d.acom_; }
  static Matrix3Xd& Jcom(Data& d) { return d.Jcom_; }
};

}  // namespace mrqp::detail
