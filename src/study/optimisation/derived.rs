//! Derived quantities (`[[derived]]`: ratios, products and means of computed quantities, for
//! seeds) and the `[den_hartog]` section, validated.

use std::collections::HashSet;

use toml::Spanned;

use super::schema::{DenHartogSpec, DerivedSpec, Operand};
use super::{span, Context, Result};
use crate::analysis::den_hartog::DenHartog;

/// Most operands of a derived quantity: a product of 16 magnitudes up to 1e15 stays below
/// 1e240, far from overflow; 100 000 operands of 2 overflowed to `inf`.
pub const MAX_OPERANDS: usize = 16;

/// How a derived quantity combines its operands.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DerivedOp {
    /// a / b.
    Ratio,
    /// a · b · …
    Product,
    /// (a + b + …)/n.
    Mean,
    /// (a · b · …)^(1/n).
    GeometricMean,
}

/// A quantity computed from others (A.3: comfort factor = best comfort rate / V3 crit.b).
#[derive(Clone, Debug, PartialEq)]
pub struct Derived {
    /// Its name, usable by seeds and later derived quantities.
    pub name: String,
    /// The operation.
    pub op: DerivedOp,
    /// Operands, resolved when the quantities are known.
    pub operands: Vec<Operand>,
    /// 1-based line and column, for errors.
    pub location: (usize, usize),
}

impl Derived {
    /// Evaluate against known quantities; Err names the missing operand.
    pub fn evaluate(
        &self,
        known: &std::collections::BTreeMap<String, f64>,
    ) -> std::result::Result<f64, String> {
        let vals = self
            .operands
            .iter()
            .map(|o| match o {
                Operand::Number(x) => Ok(*x),
                Operand::Name(n) => known.get(n).copied().ok_or_else(|| n.clone()),
            })
            .collect::<std::result::Result<Vec<f64>, String>>()?;
        let n = vals.len() as f64;
        Ok(match self.op {
            DerivedOp::Ratio => vals[0] / vals[1],
            DerivedOp::Product => vals.iter().product(),
            DerivedOp::Mean => vals.iter().sum::<f64>() / n,
            DerivedOp::GeometricMean => vals.iter().product::<f64>().powf(1.0 / n),
        })
    }
}

impl Context<'_> {
    pub(in crate::study) fn derived(&self, specs: &[DerivedSpec]) -> Result<Vec<Derived>> {
        let mut seen = HashSet::new();
        specs
            .iter()
            .map(|d| {
                let key = format!("derived.{}", d.name.get_ref());
                self.name(&d.name, &format!("{key}.name"))?;
                if !seen.insert(d.name.get_ref().clone()) {
                    return self.err(span(&d.name), &key, "defined twice");
                }
                let op = match d.op.get_ref().as_str() {
                    "ratio" => DerivedOp::Ratio,
                    "product" => DerivedOp::Product,
                    "mean" => DerivedOp::Mean,
                    "geometric_mean" => DerivedOp::GeometricMean,
                    other => {
                        return self.err(
                            span(&d.op),
                            &format!("{key}.op"),
                            format!(
                            "unknown op `{other}`: expected ratio, product, mean or geometric_mean"
                        ),
                        )
                    }
                };
                let n = d.of.get_ref().len();
                if (op == DerivedOp::Ratio && n != 2) || n == 0 {
                    return self.err(
                        span(&d.of),
                        &format!("{key}.of"),
                        "ratio takes exactly two operands; the others at least one",
                    );
                }
                if n > MAX_OPERANDS {
                    return self.err(
                        span(&d.of),
                        &format!("{key}.of"),
                        format!("expected at most {MAX_OPERANDS} operands, found {n}"),
                    );
                }
                for x in d.of.get_ref().iter().filter_map(|o| match o {
                    Operand::Number(x) => Some(*x),
                    Operand::Name(_) => None,
                }) {
                    let bad = (!x.is_finite())
                        .then(|| format!("expected a finite number, found {x}"))
                        .or_else(|| crate::study::magnitude::out_of_range(x, true));
                    if let Some(m) = bad {
                        return self.err(span(&d.of), &format!("{key}.of"), m);
                    }
                }
                Ok(Derived {
                    name: d.name.get_ref().clone(),
                    op,
                    operands: d.of.get_ref().clone(),
                    location: self.loc.line_column(span(&d.name).start),
                })
            })
            .collect()
    }

    pub(in crate::study) fn den_hartog(&self, d: &DenHartogSpec) -> Result<DenHartog> {
        let body = |s: &Spanned<String>, key: &str| self.loc.body(self.network, s, key);
        Ok(DenHartog {
            main: body(&d.main, "den_hartog.main")?,
            absorber: body(&d.absorber, "den_hartog.absorber")?,
            main_spring: self.connector(&d.main_spring, "den_hartog.main_spring")?,
            absorber_spring: self.connector(&d.absorber_spring, "den_hartog.absorber_spring")?,
        })
    }
}
