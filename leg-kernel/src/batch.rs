//! Many states per call, for simulation sweeps and design studies: [`map`] runs a kernel over
//! slices of inputs; with the `simd` feature, [`map_lanes`] runs the *same generated body* on
//! `wide` SIMD lanes (f64x4, f32x8), several states per evaluation.
//!
//! ```
//! use leg_kernel::{batch, wright1999 as leg};
//! let q: Vec<[f64; 4]> = (0..10).map(|i| [0.1 * i as f64, 0.4, -0.8, 0.3]).collect();
//! let mut h = vec![[[0.0; 4]; 4]; q.len()];
//! batch::map(&q, &mut h, |q| leg::mass_matrix(q)).unwrap();
//! # #[cfg(feature = "simd")]
//! batch::map_lanes(&q, &mut h, |q| leg::mass_matrix(&q)).unwrap();
//!
//! // Several arguments: tuples of the typed inputs, packed field by field.
//! let states: Vec<_> = q
//!     .iter()
//!     .map(|&q| (leg::JointState { q, qd: [0.0; 4] }, [0.0; 4], leg::Body::at_rest(leg::Euler321([0.0; 3])), leg::GroundForce([0.0; 3])))
//!     .collect();
//! let mut tau = vec![[0.0; 4]; states.len()];
//! batch::map(&states, &mut tau, |(x, qdd, body, f)| leg::inverse_dynamics(x, qdd, body, f)).unwrap();
//! # #[cfg(feature = "simd")]
//! batch::map_lanes(&states, &mut tau, |(x, qdd, body, f)| leg::inverse_dynamics(&x, &qdd, &body, &f)).unwrap();
//! ```

/// The input and output slices of a batch differ in length; nothing was evaluated.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct LengthMismatch {
    /// Number of inputs.
    pub inputs: usize,
    /// Number of outputs.
    pub outputs: usize,
}

impl core::fmt::Display for LengthMismatch {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(f, "{} inputs but room for {} outputs", self.inputs, self.outputs)
    }
}

fn same_length(inputs: usize, outputs: usize) -> Result<(), LengthMismatch> {
    if inputs == outputs { Ok(()) } else { Err(LengthMismatch { inputs, outputs }) }
}

/// `outputs[i] = kernel(&inputs[i])` for every `i`.
pub fn map<I, O>(inputs: &[I], outputs: &mut [O], kernel: impl Fn(&I) -> O) -> Result<(), LengthMismatch> {
    same_length(inputs.len(), outputs.len())?;
    for (x, y) in inputs.iter().zip(outputs) {
        *y = kernel(x);
    }
    Ok(())
}

/// A kernel argument or result that packs into `W` SIMD lanes: f64 into `wide::f64x4`
/// (`W` = 4), f32 into `wide::f32x8` (`W` = 8), and arrays and tuples of those element-wise.
#[cfg(feature = "simd")]
pub trait Lanes<const W: usize>: Copy + Default {
    /// The packed type, which implements [`Scalar`](crate::Scalar) for scalars.
    type Wide: Copy;
    /// Packs the values `item(0)`, …, `item(W − 1)`, one per lane.
    fn gather(item: impl Fn(usize) -> Self) -> Self::Wide;
    /// The value in lane `j` (the default for `j ≥ W`).
    fn lane(wide: &Self::Wide, j: usize) -> Self;
}

#[cfg(feature = "simd")]
macro_rules! lanes_scalar {
    ($t:ty, $wide:ty, $w:literal) => {
        impl Lanes<$w> for $t {
            type Wide = $wide;
            #[inline]
            fn gather(item: impl Fn(usize) -> Self) -> Self::Wide {
                <$wide>::new(core::array::from_fn(item))
            }
            #[inline]
            fn lane(wide: &Self::Wide, j: usize) -> Self {
                wide.to_array().get(j).copied().unwrap_or_default()
            }
        }
    };
}

#[cfg(feature = "simd")]
lanes_scalar!(f64, wide::f64x4, 4);
#[cfg(feature = "simd")]
lanes_scalar!(f32, wide::f32x8, 8);

#[cfg(feature = "simd")]
impl<const W: usize, T: Lanes<W>, const N: usize> Lanes<W> for [T; N]
where
    [T; N]: Default,
{
    type Wide = [T::Wide; N];
    #[inline]
    fn gather(item: impl Fn(usize) -> Self) -> Self::Wide {
        core::array::from_fn(|i| T::gather(|j| item(j).get(i).copied().unwrap_or_default()))
    }
    #[inline]
    fn lane(wide: &Self::Wide, j: usize) -> Self {
        wide.map(|w| T::lane(&w, j))
    }
}

#[cfg(feature = "simd")]
macro_rules! lanes_tuple {
    ($($name:ident $idx:tt),+) => {
        impl<const W: usize, $($name: Lanes<W>),+> Lanes<W> for ($($name,)+) {
            type Wide = ($($name::Wide,)+);
            #[inline]
            fn gather(item: impl Fn(usize) -> Self) -> Self::Wide {
                ($($name::gather(|j| item(j).$idx),)+)
            }
            #[inline]
            fn lane(wide: &Self::Wide, j: usize) -> Self {
                ($($name::lane(&wide.$idx, j),)+)
            }
        }
    };
}

#[cfg(feature = "simd")]
mod tuples {
    use super::Lanes;
    lanes_tuple!(A 0);
    lanes_tuple!(A 0, B 1);
    lanes_tuple!(A 0, B 1, C 2);
    lanes_tuple!(A 0, B 1, C 2, D 3);
    lanes_tuple!(A 0, B 1, C 2, D 3, E 4);
    lanes_tuple!(A 0, B 1, C 2, D 3, E 4, F 5);
    lanes_tuple!(A 0, B 1, C 2, D 3, E 4, F 5, G 6);
    lanes_tuple!(A 0, B 1, C 2, D 3, E 4, F 5, G 6, H 7);
}

/// The kernels' typed inputs pack field by field: a `JointState<f64, 4>` of lanes is a
/// `JointState<f64x4, 4>`, which the generated functions take like any other.
#[cfg(feature = "simd")]
mod inputs {
    use super::Lanes;
    use crate::input::*;

    macro_rules! lanes_newtype {
        ($($ty:ident($inner:ty => $wide:ty)),*) => {$(
            impl<const W: usize, T: Lanes<W>> Lanes<W> for $ty<T>
            where
                $inner: Lanes<W, Wide = $wide>,
            {
                type Wide = $ty<T::Wide>;
                #[inline]
                fn gather(item: impl Fn(usize) -> Self) -> Self::Wide {
                    $ty(<$inner>::gather(|j| item(j).0))
                }
                #[inline]
                fn lane(wide: &Self::Wide, j: usize) -> Self {
                    $ty(<$inner>::lane(&wide.0, j))
                }
            }
        )*};
    }

    lanes_newtype!(
        Euler321([T; 3] => [T::Wide; 3]),
        RotationMatrix([[T; 3]; 3] => [[T::Wide; 3]; 3]),
        Down([T; 3] => [T::Wide; 3]),
        GroundForce([T; 3] => [T::Wide; 3]),
        GroundForceFoot([T; 3] => [T::Wide; 3]),
        EulerRates([T; 3] => [T::Wide; 3]),
        EulerAccelerations([T; 3] => [T::Wide; 3])
    );

    impl<const W: usize, T: Lanes<W>> Lanes<W> for Quaternion<T> {
        type Wide = Quaternion<T::Wide>;
        #[inline]
        fn gather(item: impl Fn(usize) -> Self) -> Self::Wide {
            Quaternion {
                w: T::gather(|j| item(j).w),
                x: T::gather(|j| item(j).x),
                y: T::gather(|j| item(j).y),
                z: T::gather(|j| item(j).z),
            }
        }
        #[inline]
        fn lane(wide: &Self::Wide, j: usize) -> Self {
            Quaternion {
                w: T::lane(&wide.w, j),
                x: T::lane(&wide.x, j),
                y: T::lane(&wide.y, j),
                z: T::lane(&wide.z, j),
            }
        }
    }

    impl<const W: usize, T: Lanes<W>, const N: usize> Lanes<W> for JointState<T, N>
    where
        [T; N]: Lanes<W, Wide = [T::Wide; N]>,
    {
        type Wide = JointState<T::Wide, N>;
        #[inline]
        fn gather(item: impl Fn(usize) -> Self) -> Self::Wide {
            JointState { q: <[T; N]>::gather(|j| item(j).q), qd: <[T; N]>::gather(|j| item(j).qd) }
        }
        #[inline]
        fn lane(wide: &Self::Wide, j: usize) -> Self {
            JointState { q: <[T; N]>::lane(&wide.q, j), qd: <[T; N]>::lane(&wide.qd, j) }
        }
    }

    impl<const W: usize, T: Lanes<W>, const N: usize> Lanes<W> for crate::InverseDynamicsWrench<T, N>
    where
        [T; N]: Lanes<W, Wide = [T::Wide; N]>,
    {
        type Wide = crate::InverseDynamicsWrench<T::Wide, N>;
        #[inline]
        fn gather(item: impl Fn(usize) -> Self) -> Self::Wide {
            crate::InverseDynamicsWrench {
                tau: <[T; N]>::gather(|j| item(j).tau),
                shoulder_force: <[T; 3]>::gather(|j| item(j).shoulder_force),
                shoulder_torque: <[T; 3]>::gather(|j| item(j).shoulder_torque),
            }
        }
        #[inline]
        fn lane(wide: &Self::Wide, j: usize) -> Self {
            crate::InverseDynamicsWrench {
                tau: <[T; N]>::lane(&wide.tau, j),
                shoulder_force: <[T; 3]>::lane(&wide.shoulder_force, j),
                shoulder_torque: <[T; 3]>::lane(&wide.shoulder_torque, j),
            }
        }
    }

    impl<const W: usize, T: Lanes<W>, const N: usize> Lanes<W> for crate::ControlStep<T, N>
    where
        [T; N]: Lanes<W, Wide = [T::Wide; N]>,
        [[T; N]; 3]: Lanes<W, Wide = [[T::Wide; N]; 3]>,
    {
        type Wide = crate::ControlStep<T::Wide, N>;
        #[inline]
        fn gather(item: impl Fn(usize) -> Self) -> Self::Wide {
            crate::ControlStep {
                tau: <[T; N]>::gather(|j| item(j).tau),
                foot_position: <[T; 3]>::gather(|j| item(j).foot_position),
                foot_jacobian: <[[T; N]; 3]>::gather(|j| item(j).foot_jacobian),
                foot_jacobian_dot_qd: <[T; 3]>::gather(|j| item(j).foot_jacobian_dot_qd),
            }
        }
        #[inline]
        fn lane(wide: &Self::Wide, j: usize) -> Self {
            crate::ControlStep {
                tau: <[T; N]>::lane(&wide.tau, j),
                foot_position: <[T; 3]>::lane(&wide.foot_position, j),
                foot_jacobian: <[[T; N]; 3]>::lane(&wide.foot_jacobian, j),
                foot_jacobian_dot_qd: <[T; 3]>::lane(&wide.foot_jacobian_dot_qd, j),
            }
        }
    }

    impl<const W: usize, T: Lanes<W>, const N: usize> Lanes<W> for crate::InverseDynamicsPartials<T, N>
    where
        [[T; N]; N]: Lanes<W, Wide = [[T::Wide; N]; N]>,
    {
        type Wide = crate::InverseDynamicsPartials<T::Wide, N>;
        #[inline]
        fn gather(item: impl Fn(usize) -> Self) -> Self::Wide {
            crate::InverseDynamicsPartials {
                dq: <[[T; N]; N]>::gather(|j| item(j).dq),
                dqd: <[[T; N]; N]>::gather(|j| item(j).dqd),
                mass_matrix: <[[T; N]; N]>::gather(|j| item(j).mass_matrix),
            }
        }
        #[inline]
        fn lane(wide: &Self::Wide, j: usize) -> Self {
            crate::InverseDynamicsPartials {
                dq: <[[T; N]; N]>::lane(&wide.dq, j),
                dqd: <[[T; N]; N]>::lane(&wide.dqd, j),
                mass_matrix: <[[T; N]; N]>::lane(&wide.mass_matrix, j),
            }
        }
    }

    impl<const W: usize, T: Lanes<W>, const N: usize> Lanes<W> for crate::ForwardDynamicsPartials<T, N>
    where
        [[T; N]; N]: Lanes<W, Wide = [[T::Wide; N]; N]>,
    {
        type Wide = crate::ForwardDynamicsPartials<T::Wide, N>;
        #[inline]
        fn gather(item: impl Fn(usize) -> Self) -> Self::Wide {
            crate::ForwardDynamicsPartials {
                dq: <[[T; N]; N]>::gather(|j| item(j).dq),
                dqd: <[[T; N]; N]>::gather(|j| item(j).dqd),
                dtau: <[[T; N]; N]>::gather(|j| item(j).dtau),
            }
        }
        #[inline]
        fn lane(wide: &Self::Wide, j: usize) -> Self {
            crate::ForwardDynamicsPartials {
                dq: <[[T; N]; N]>::lane(&wide.dq, j),
                dqd: <[[T; N]; N]>::lane(&wide.dqd, j),
                dtau: <[[T; N]; N]>::lane(&wide.dtau, j),
            }
        }
    }

    impl<const W: usize, T: Lanes<W>> Lanes<W> for FreeFlyer<T>
    where
        [T; 3]: Lanes<W, Wide = [T::Wide; 3]>,
    {
        type Wide = FreeFlyer<T::Wide>;
        #[inline]
        fn gather(item: impl Fn(usize) -> Self) -> Self::Wide {
            FreeFlyer {
                attitude: Quaternion::gather(|j| item(j).attitude),
                v: <[T; 3]>::gather(|j| item(j).v),
                omega: <[T; 3]>::gather(|j| item(j).omega),
            }
        }
        #[inline]
        fn lane(wide: &Self::Wide, j: usize) -> Self {
            FreeFlyer {
                attitude: Quaternion::lane(&wide.attitude, j),
                v: <[T; 3]>::lane(&wide.v, j),
                omega: <[T; 3]>::lane(&wide.omega, j),
            }
        }
    }

    impl<const W: usize, T: Lanes<W>> Lanes<W> for BaseAcceleration<T>
    where
        [T; 3]: Lanes<W, Wide = [T::Wide; 3]>,
    {
        type Wide = BaseAcceleration<T::Wide>;
        #[inline]
        fn gather(item: impl Fn(usize) -> Self) -> Self::Wide {
            BaseAcceleration {
                v_dot: <[T; 3]>::gather(|j| item(j).v_dot),
                omega_dot: <[T; 3]>::gather(|j| item(j).omega_dot),
            }
        }
        #[inline]
        fn lane(wide: &Self::Wide, j: usize) -> Self {
            BaseAcceleration {
                v_dot: <[T; 3]>::lane(&wide.v_dot, j),
                omega_dot: <[T; 3]>::lane(&wide.omega_dot, j),
            }
        }
    }

    impl<const W: usize, T: Lanes<W>, const F: usize> Lanes<W> for Contacts<T, F>
    where
        [[T; 3]; F]: Lanes<W, Wide = [[T::Wide; 3]; F]>,
    {
        type Wide = Contacts<T::Wide, F>;
        #[inline]
        fn gather(item: impl Fn(usize) -> Self) -> Self::Wide {
            Contacts(<[[T; 3]; F]>::gather(|j| item(j).0))
        }
        #[inline]
        fn lane(wide: &Self::Wide, j: usize) -> Self {
            Contacts(<[[T; 3]; F]>::lane(&wide.0, j))
        }
    }

    impl<const W: usize, T: Lanes<W>, const F: usize> Lanes<W> for Stance<T, F>
    where
        [T; F]: Lanes<W, Wide = [T::Wide; F]>,
    {
        type Wide = Stance<T::Wide, F>;
        #[inline]
        fn gather(item: impl Fn(usize) -> Self) -> Self::Wide {
            Stance(<[T; F]>::gather(|j| item(j).0))
        }
        #[inline]
        fn lane(wide: &Self::Wide, j: usize) -> Self {
            Stance(<[T; F]>::lane(&wide.0, j))
        }
    }

    impl<const W: usize, T: Lanes<W>, A: Lanes<W>> Lanes<W> for BodyMotion<T, A>
    where
        [T; 3]: Lanes<W, Wide = [T::Wide; 3]>,
    {
        type Wide = BodyMotion<T::Wide, A::Wide>;
        #[inline]
        fn gather(item: impl Fn(usize) -> Self) -> Self::Wide {
            BodyMotion {
                attitude: A::gather(|j| item(j).attitude),
                omega0: <[T; 3]>::gather(|j| item(j).omega0),
                alpha0: <[T; 3]>::gather(|j| item(j).alpha0),
                r0dd: <[T; 3]>::gather(|j| item(j).r0dd),
            }
        }
        #[inline]
        fn lane(wide: &Self::Wide, j: usize) -> Self {
            BodyMotion {
                attitude: A::lane(&wide.attitude, j),
                omega0: <[T; 3]>::lane(&wide.omega0, j),
                alpha0: <[T; 3]>::lane(&wide.alpha0, j),
                r0dd: <[T; 3]>::lane(&wide.r0dd, j),
            }
        }
    }
}

/// `outputs[i] = kernel(inputs[i])` for every `i`, `W` states per call of `kernel`, which is a
/// generated function instantiated at the lane type. A last, partial group fills its spare
/// lanes with its first state (computed and discarded). Inputs of several arguments are tuples.
#[cfg(feature = "simd")]
pub fn map_lanes<const W: usize, I: Lanes<W>, O: Lanes<W>>(
    inputs: &[I],
    outputs: &mut [O],
    kernel: impl Fn(I::Wide) -> O::Wide,
) -> Result<(), LengthMismatch> {
    same_length(inputs.len(), outputs.len())?;
    for (xs, ys) in inputs.chunks(W).zip(outputs.chunks_mut(W)) {
        let first = xs.first().copied().unwrap_or_default();
        let wide = kernel(I::gather(|j| xs.get(j).copied().unwrap_or(first)));
        for (j, y) in ys.iter_mut().enumerate() {
            *y = O::lane(&wide, j);
        }
    }
    Ok(())
}
