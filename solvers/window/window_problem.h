#pragma once
// WindowProblem: a sliding window's least-squares problem in a form that
// both solvers read (solvers/window/sliding_window.h builds it): pose blocks
// (ambient layout of one PoseParameterization, some held constant),
// alignment terms (one frame's points on its tracking image,
// costs/alignment_cost.h) and factor terms (ceres::CostFunction on pose
// blocks: the window factors of costs/pose_factors.h, costs/marginal_prior.h
// and a subclass's own; no loss).
//  * AddToCeres: the Ceres problem (alignment residuals through
//    AddAlignmentResiduals, factors as residual blocks; the problem takes
//    ownership of the factors' cost functions).
//  * Linearize: cost and Gauss-Newton normal equations over the FREE blocks
//    in the tangent of param.manifold() (the space Ceres' LM works in):
//    alignment terms through LinearizeAlignment (the Ceres cost's residuals,
//    Jacobians and corrector), factors through their CostFunction::Evaluate
//    (ambient Jacobian times Manifold::PlusJacobian, as Ceres forms it). The
//    cost is Ceres': sum 0.5 rho(r^2) + sum 0.5 |r_factor|^2.
// Free blocks are numbered 0..F-1 in the order of `x`, skipping constants;
// H is 6F x 6F (tangent size 6), block (i, j) couples free blocks i and j.
#include <ceres/cost_function.h>
#include <ceres/loss_function.h>
#include <ceres/problem.h>

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "core/camera.h"
#include "costs/pose_parameterization.h"
#include "representations/tracking_image.h"

namespace evtrack {

struct WindowProblem {
  // Lifetimes: param, loss, cam, images and points must outlive the problem
  // (and any Ceres problem made from it).
  const PoseParameterization* param = nullptr;
  const ceres::LossFunction* loss = nullptr;  // the alignment terms' loss (may be null)
  const PinholeCamera* cam = nullptr;
  int points_per_block = 50;  // AlignmentCostOptions for AddToCeres
  bool autodiff = false;

  struct Alignment {
    int block = 0;
    const TrackingImage* image = nullptr;
    const std::vector<Eigen::Vector3d>* points = nullptr;  // in the frame the block's pose maps from
  };
  struct Factor {
    std::unique_ptr<ceres::CostFunction> cost;
    std::vector<int> blocks;
  };
  std::vector<std::vector<double>> x;  // per block, ambient (pointers stay valid: never resized after build)
  std::vector<bool> constant;
  std::vector<Alignment> alignments;
  std::vector<Factor> factors;

  int AddBlock(const SE3& T);  // returns the block index
  int num_blocks() const { return static_cast<int>(x.size()); }
  // Free-block index of each block (-1 for constants) and their count.
  std::vector<int> FreeIndex(int* num_free) const;

  // Releases the factors' cost functions into `problem` (made with
  // AlignmentProblemOptions()); the factors are left empty.
  void AddToCeres(ceres::Problem* problem);

  struct Normal {
    double cost = 0.0;
    Eigen::MatrixXd H;  // 6F x 6F, symmetric
    Eigen::VectorXd g;  // 6F: J^T r
    bool finite = true;
  };
  // At the blocks' values `xs` (one ambient pointer per block, e.g. the x
  // above or candidate values); normal = false: the cost only.
  void Linearize(const std::vector<const double*>& xs, bool normal, Normal* out) const;
  // The largest |free block index difference| any term couples (0 = block
  // diagonal): the band of H.
  int BlockBandwidth() const;
};

}  // namespace evtrack
