// One set of a campaign through the Euler baseline (paper 2.3): alignment
// on the first static period, 1D or 3D Euler integration, and the
// transfers between consecutive occupations (static periods with AC
// readings, docs/campaign.md), each from its own ride.
//
// Orientation of an occupation (docs/conventions.md: Hz + o = heading + delta):
//   o_j = mean over its readings i of (A_i - Hz_i),
// A_i the azimuth of the line of sight in autocollimation at the reading's
// epoch t_i: for 1D A_i = heading(t_i) + delta (level platform); for 3D
// A_i from the GAP1 model of docs/conventions.md (models/ac_observation.h) with the
// integrated attitude at t_i, delta and eps (heading + delta when level).
// Readings are face-I reduced by the readers; the heading is taken at each
// reading's own epoch, so the time between readings is integrated too.
// delta cancels in o_B - o_A (it is 0 in 1D when the campaign says
// 'estimate').
//
// The heading is integrated in the local-level frame of the platform's
// current position (euler_integration.h; the rests at their stations'
// positions, as in the batch adjustment), so o_j refers to the local north
// of station j and a transfer over 500 m east-west holds the meridian
// convergence, as the batch's and the simulator's do.
//
// Orientation offset of a transfer A -> B: o_B - o_A = (heading_B -
// heading_A) - (Hz_B - Hz_A), wrapped to (-pi, pi].
//
// A priori sigma of a transfer (white gyro noise and AC readings only).
// The heading error is e = int_{t_A}^{t_B} n dt - T b^, with n the white
// rate noise of PSD q = ARW^2 (rad^2/s) and b^ = (1/T_al) int_al n dt the
// bias error of the alignment mean over [a0, a1], T_al = a1 - a0,
// T = t_B - t_A (mean reading epochs). With L the overlap of [t_A, t_B]
// and [a0, a1] (the readings of the first rest lie inside the alignment):
//   sigma^2 = q (T + T^2 / T_al - 2 T L / T_al)
//             + sigma_ac^2 (1/n_A + 1/n_B),
// n_A, n_B the readings.
//
// Completed a priori (issue 11; TransferNoise, the campaign's IMU model):
//  * gyro scale factor s (1 sigma sigma_s = gyro_scale_ppm 1e-6, one per
//    campaign: the same IMU in every set): the heading change dh of the
//    transfer (integrated, full turns included) is read as (1 + s) dh, so
//      C_km += sigma_s^2 dh_k dh_m
//    for every pair of transfers, also across sets (rotation about the one
//    sensitive axis that carries it; a 360 deg turn at 50 ppm: 20 mgon);
//  * bias instability: the bias during the transfer is not the
//    alignment's. With x(t) the bias drift, the error of transfer k over
//    I_k = [t_from, t_to] (T_k = t_to - t_from) is
//      e_k = int_{I_k} x dt - T_k b^,  b^ = (1/T_al) int_{al} x dt
//    (b^ the alignment's mean). For a Gauss-Markov drift (sigma_GM = BI
//    0.664 / 0.6166, correlation e^{-|s - t| / tau_c}) exactly
//      C_km += sigma_GM^2 (J(I_k, I_m) - (T_m / T_al) J(I_k, al)
//                          - (T_k / T_al) J(I_m, al)
//                          + (T_k T_m / T_al^2) J(al, al)),
//    J(A, B) = int_A int_B e^{-|s - t| / tau_c} ds dt, in closed form with
//    G(u) = tau^2 e^{-|u| / tau} + tau |u| (G'' = the kernel):
//      J([a, b], [c, d]) = G(b - c) - G(a - c) - G(b - d) + G(a - d)
//    (signed by the direction of each interval). The bias at the transfer's
//    mid epoch against the alignment's mid epoch, T_k T_m sigma_GM^2 (1 +
//    e^{-|m_k - m_m|/tau} - e^{-|m_k - t0|/tau} - e^{-|m_m - t0|/tau}),
//    overstates it where tau_c is not long against the transfer and the
//    alignment: on gauss_markov_drift.yaml (BI 0.5 deg/h, tau_c 300 s,
//    200 s alignment) 31.2 against 17.6 mgon for the first transfer, the
//    Monte Carlo SD 0.59 to 0.78 of that sigma. For flicker bias (no
//    tau_c) the lag-independent bound sigma_b = 0.664 BI (the Allan
//    floor): var 2 sigma_b^2 T_k^2 per transfer, sigma_b^2 T_k T_m between
//    two (the shared alignment value). KVH 1750, BI 0.025 deg/h, tau_c
//    1000 s: the shaft's 0.26 mgon.
//
// Covariance of two transfers k, m of one set (same model): the gyro parts
// share the alignment bias and overlap in time only where their intervals
// do, the AC parts share the readings of a common occupation:
//   C_km = q (|I_k n I_m| - T_k L_m / T_al - T_m L_k / T_al
//             + T_k T_m / T_al)
//          + sum over occupations p shared by k and m of s_k(p) s_m(p)
//            sigma_ac^2 / n_p,
// s(p) = +1 where p is the transfer's `from` occupation and -1 where it is
// its `to` (the offset is minus Hz_B plus Hz_A). For A -> B -> A the two
// transfers are negatively correlated by -sigma_ac^2 / n_B: the readings at
// B cancel in the loop misclosure and are counted once, not twice, in a
// station combined from both rides.
#ifndef AZT_ESTIMATOR_EULER_TRANSFER_H_
#define AZT_ESTIMATOR_EULER_TRANSFER_H_

#include <string>
#include <vector>

#include <Eigen/Core>

#include "estimator/result.h"
#include "estimator/set_data.h"

namespace azt {

struct TransferOptions {
  Method method = Method::kEuler3d;
  // The first static period must last this long for the alignment (s).
  double min_alignment_s = 10.0;
};

// Readings of one station in one static period.
struct Occupation {
  std::string station;
  int period = -1;
  std::vector<int> readings;  // indices into SetData::ac
  double mean_time_s = 0.0;
};

// Occupations of a set in time order. Throws InputError (the reading's
// file and line) for a reading outside every static period.
std::vector<Occupation> FindOccupations(const SetData& set);

// The error model of the transfers' a priori covariance (above).
struct TransferNoise {
  double arw_deg_per_h_per_sqrt_hz = 0.0;
  double ac_sigma_rad = 0.0;
  double gyro_scale_ppm = 0.0;             // <= 0: no scale term
  double bias_instability_deg_per_h = 0.0; // <= 0: no drift term
  double bias_correlation_time_s = 0.0;    // <= 0: flicker bound
};
TransferNoise TransferNoiseOf(const CampaignData& campaign);

// The complete covariance (rad^2) of a set's transfers (ARW, AC readings,
// bias instability, scale factor); [a0_s, a1_s] is the alignment.
Eigen::MatrixXd TransferCovarianceRad2(
    const TransferNoise& noise, double alignment_t0_s, double alignment_t1_s,
    const std::vector<TransferResult>& transfers);
// J([a, b], [c, d]) = int_a^b int_c^d e^{-|s - t| / tau} dt ds (header),
// signed: swapping a bound changes the sign.
double GaussMarkovDoubleIntegral(double tau_s, double a_s, double b_s,
                                 double c_s, double d_s);
// The scale-factor term sigma_s^2 dh_k dh_m between two transfers (of any
// sets).
double TransferScaleCovarianceRad2(const TransferNoise& noise,
                                   const TransferResult& a,
                                   const TransferResult& b);

// A priori sigma (rad) of a transfer, formula above (white gyro noise and
// AC readings only; TransferCovarianceRad2 with TransferNoise completes it).
double TransferSigmaRad(double arw_deg_per_h_per_sqrt_hz, double t_from_s,
                        double t_to_s, double alignment_t0_s,
                        double alignment_t1_s, double ac_sigma_rad,
                        int n_from, int n_to);

// Processes one set. Throws InputError for bad input of the set (no static
// period, reading outside every static period, station unknown to the
// campaign, first static period too short, fewer than two occupations).
// Method::kBatch is not handled here (std::invalid_argument).
SetResult ProcessSet(const CampaignData& campaign, const SetData& set,
                     const TransferOptions& options);

// The covariance (rad^2) of a set's transfers, formula above; [a0_s, a1_s]
// is the alignment. Transfers of one set in time order.
Eigen::MatrixXd TransferCovarianceRad2(
    double arw_deg_per_h_per_sqrt_hz, double alignment_t0_s,
    double alignment_t1_s, double ac_sigma_rad,
    const std::vector<TransferResult>& transfers);

// Sums of the orientation offsets of consecutive transfers that return to
// their start (A -> B -> A), non-overlapping, in order. Their sigma is from
// `covariance_rad2` (the transfers' joint covariance) when it is given and
// matches, else from the transfers' own sigmas as if independent.
std::vector<LoopMisclosure> FindLoops(
    const std::vector<TransferResult>& t,
    const Eigen::MatrixXd& covariance_rad2 = Eigen::MatrixXd());

}  // namespace azt

#endif  // AZT_ESTIMATOR_EULER_TRANSFER_H_
