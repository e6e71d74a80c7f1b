//! The Rust printer: a [`Plan`] to one formatted module (syn/quote tokens, prettyplease) and
//! its table data file (the tables' coefficients, `vdyn_runtime::table_data`, embedded by
//! `include_bytes!`: the module's text holds code, not numbers). Kernels index the state by
//! the `coordinate::*` and `input::*` constants and carry the lowering's stage names as
//! comments. A printer only: every decision was made in the plan. Deterministic: the same
//! plan gives the same bytes.

use proc_macro2::{Ident, Literal, Span, TokenStream};
use quote::{format_ident, quote};

use std::path::Path;

use vdyn_runtime::contact::ContactMethod;
use vdyn_runtime::road::{CrgNanFill, FrictionRegion, GridInterpolation, RoadConfig};
use vdyn_runtime::table::Extrapolation;

use super::plan::{Kernel, KernelKind, Load, MatrixName, Op, ParameterField, Plan, Store, ValueId};
use super::table_parts;
use super::CodegenError;

/// A finite `f64` as tokens (`-` and an unsuffixed literal that round-trips).
fn float(v: f64) -> TokenStream {
    let lit = Literal::f64_unsuffixed(v.abs());
    if v.is_sign_negative() && v != 0.0 {
        quote!(-#lit)
    } else {
        quote!(#lit)
    }
}

/// An `f64` that may be infinite (friction regions across the whole road).
fn float_or_infinity(v: f64) -> TokenStream {
    match v {
        f64::INFINITY => quote!(f64::INFINITY),
        f64::NEG_INFINITY => quote!(f64::NEG_INFINITY),
        _ => float(v),
    }
}

fn temp(v: ValueId) -> Ident {
    format_ident!("t{}", v)
}

fn upper_ident(name: &str) -> Ident {
    Ident::new(&name.to_ascii_uppercase(), Span::call_site())
}

fn index_path(field: &ParameterField, flat: usize) -> TokenStream {
    let mut idx = Vec::new();
    let mut rest = flat;
    for (d, _) in field.shape.iter().enumerate() {
        let stride: usize = field.shape[d + 1..].iter().product();
        idx.push(Literal::usize_unsuffixed(rest / stride));
        rest %= stride;
    }
    let name = format_ident!("{}", field.name);
    quote!(p.#name #([#idx])*)
}

/// The expression of an operand: constants and loads inline, computed values by name.
fn operand(plan: &Plan, kernel: &Kernel, v: ValueId) -> TokenStream {
    match kernel.instructions[v as usize] {
        Op::Constant(c) => float(c),
        Op::Load(l) => load(plan, l),
        Op::TableOutput { call, output, part } => {
            let t = temp(call);
            let k = Literal::usize_unsuffixed(output);
            match part {
                0 => quote!(#t[#k].value),
                1 | 2 => {
                    let i = Literal::usize_unsuffixed(usize::from(part - 1));
                    quote!(#t[#k].d[#i])
                }
                _ => {
                    let i = Literal::usize_unsuffixed(usize::from((part - 3) / 2));
                    let j = Literal::usize_unsuffixed(usize::from((part - 3) % 2));
                    quote!(#t[#k].dd[#i][#j])
                }
            }
        }
        Op::TyreOutput { call, output } => {
            let t = temp(call);
            let k = Literal::usize_unsuffixed(usize::from(output));
            quote!(#t[#k])
        }
        _ => {
            let t = temp(v);
            quote!(#t)
        }
    }
}

/// `coordinate::ALPHA`: the index constant of coordinate `i` (its model name).
fn coordinate(plan: &Plan, i: usize) -> TokenStream {
    let name = upper_ident(&plan.coordinates[i].name);
    quote!(coordinate::#name)
}

fn load(plan: &Plan, l: Load) -> TokenStream {
    match l {
        Load::Coordinate(i) => {
            let i = coordinate(plan, i);
            quote!(q[#i])
        }
        Load::Rate(i) => {
            let i = coordinate(plan, i);
            quote!(qd[#i])
        }
        Load::Acceleration(i) => {
            let i = coordinate(plan, i);
            quote!(qdd[#i])
        }
        Load::Input { input, order } => {
            let i = upper_ident(&plan.inputs[input].name);
            let member = match order {
                0 => format_ident!("value"),
                1 => format_ident!("rate"),
                _ => format_ident!("accel"),
            };
            quote!(inputs[input::#i].#member)
        }
        Load::Parameter { field, flat } => index_path(&plan.parameters[field], flat),
        Load::Matrix {
            matrix,
            row,
            column,
        } => {
            let name = match matrix {
                MatrixName::Mass => format_ident!("mass"),
                MatrixName::Stiffness => format_ident!("stiffness"),
                MatrixName::Damping => format_ident!("damping"),
            };
            let (r, c) = (
                Literal::usize_unsuffixed(row),
                Literal::usize_unsuffixed(column),
            );
            quote!(m.#name[#r][#c])
        }
        Load::RightHandSide(i) => {
            let i = Literal::usize_unsuffixed(i);
            quote!(rhs[#i])
        }
        Load::TimeStep => quote!(dt),
        Load::Precomputed(i) => {
            let i = Literal::usize_unsuffixed(i);
            quote!(pre[#i])
        }
    }
}

/// The macro a stage comment is printed as until [`stage_comments`] turns it into a comment
/// (tokens carry no comments): `vdyn_stage_comment!(k);`, `k` the index into the comments.
const STAGE_MARKER: &str = "vdyn_stage_comment!(";

/// The stage comment statement `k` (see [`STAGE_MARKER`]).
fn stage_marker(k: usize) -> TokenStream {
    let k = Literal::usize_unsuffixed(k);
    quote!(vdyn_stage_comment!(#k);)
}

/// The printed text with every stage marker line replaced by its comment (same indentation):
/// `// kinematics: frame r, A | susp_fl`, the stage's name as `vdyn-gen --report` lists it.
fn stage_comments(text: &str, comments: &[String]) -> String {
    let mut out = String::with_capacity(text.len());
    for line in text.split_inclusive('\n') {
        let trimmed = line.trim_start();
        let comment = trimmed
            .strip_prefix(STAGE_MARKER)
            .and_then(|rest| rest.strip_suffix(");\n"))
            .and_then(|k| k.parse::<usize>().ok())
            .and_then(|k| comments.get(k));
        match comment {
            Some(c) => {
                out.push_str(&line[..line.len() - trimmed.len()]);
                out.push_str("// ");
                out.push_str(c);
                out.push('\n');
            }
            None => out.push_str(line),
        }
    }
    out
}

/// The statements of a kernel; the stage comments it marks are appended to `comments`.
fn kernel_body(plan: &Plan, kernel: &Kernel, comments: &mut Vec<String>) -> TokenStream {
    let mut statements = Vec::new();
    let mut stages = StageCursor::default();
    for (i, op) in kernel.instructions.iter().enumerate() {
        let o = |v: ValueId| operand(plan, kernel, v);
        if let Some(name) = stages.first_statement(kernel, i, op) {
            statements.push(stage_marker(comments.len()));
            comments.push(one_line(name));
        }
        let expr = match *op {
            Op::Constant(_) | Op::Load(_) | Op::TableOutput { .. } | Op::TyreOutput { .. } => {
                continue
            }
            Op::TyreCall { tyre, arguments } => {
                let name = format_ident!("{}", plan.tyres[tyre].name);
                let setup = format_ident!("{}_setup", plan.tyres[tyre].name);
                let args = arguments.iter().map(|a| o(*a));
                let result = temp(i as ValueId);
                // Off the road the call returns zeros (DESIGN §6). A relaxed tyre advances its
                // states inside a step (`step_dt`), as the generic element does; other
                // kernels (outputs) evaluate at the committed states on a copy.
                let call = match (plan.tyres[tyre].relaxation, kernel.kind) {
                    (None, _) => {
                        quote!(tyre_call(&p.#name, &p.#setup, p.road.road(), &[#(#args),*]))
                    }
                    (Some(k), KernelKind::Evaluate) => {
                        let k = Literal::usize_unsuffixed(k);
                        quote!(tyre_call_relaxed(
                            &p.#name, &p.#setup, p.road.road(), &[#(#args),*],
                            &mut relaxation[#k], step_dt,
                        ))
                    }
                    (Some(k), _) => {
                        let k = Literal::usize_unsuffixed(k);
                        quote!(tyre_call_relaxed(
                            &p.#name, &p.#setup, p.road.road(), &[#(#args),*],
                            &mut { relaxation[#k] }, None,
                        ))
                    }
                };
                statements.push(quote!(let #result = #call;));
                continue;
            }
            Op::TableCall {
                table,
                arguments,
                parts,
            } => {
                let t = &plan.tables[table];
                let name = format_ident!("{}", t.name);
                let n = Literal::usize_unsuffixed(t.outputs.len());
                let args = arguments[..t.axes.len()].iter().map(|a| o(*a));
                let result = temp(i as ValueId);
                // The table counts clamped evaluations itself (DESIGN §3). Only the parts the
                // kernel reads (bit-identical to the full evaluation's).
                let call = if table_parts::reads_everything(parts, t.outputs.len(), t.axes.len()) {
                    quote!(p.#name.eval(&[#(#args),*], &mut #result);)
                } else {
                    let masks =
                        (0..t.outputs.len()).map(|k| Literal::u8_unsuffixed(parts.output(k)));
                    quote!(p.#name.eval_parts(&[#(#args),*], &[#(#masks),*], &mut #result);)
                };
                statements.push(quote! {
                    let mut #result = [TableValue::default(); #n];
                    #call
                });
                continue;
            }
            Op::Add(a, b) => {
                let (a, b) = (o(a), o(b));
                quote!(#a + #b)
            }
            Op::Sub(a, b) => {
                let (a, b) = (o(a), o(b));
                quote!(#a - #b)
            }
            Op::Mul(a, b) => {
                let (a, b) = (o(a), o(b));
                quote!(#a * #b)
            }
            Op::Div(a, b) => {
                let (a, b) = (o(a), o(b));
                quote!(#a / #b)
            }
            Op::Neg(a) => {
                let a = o(a);
                quote!(-#a)
            }
            Op::Sin(a) => {
                let a = o(a);
                quote!(#a.sin())
            }
            Op::Cos(a) => {
                let a = o(a);
                quote!(#a.cos())
            }
            Op::Sqrt(a) => {
                let a = o(a);
                quote!(#a.sqrt())
            }
            Op::Atan2(y, x) => {
                let (y, x) = (o(y), o(x));
                quote!(#y.atan2(#x))
            }
            Op::Tan(a) => {
                let a = o(a);
                quote!(#a.tan())
            }
            Op::Atan(a) => {
                let a = o(a);
                quote!(#a.atan())
            }
            Op::Exp(a) => {
                let a = o(a);
                quote!(#a.exp())
            }
            Op::Ln(a) => {
                let a = o(a);
                quote!(#a.ln())
            }
            Op::Abs(a) => {
                let a = o(a);
                quote!(#a.abs())
            }
            Op::Powf(a, e) => {
                let (a, e) = (o(a), o(e));
                quote!(#a.powf(#e))
            }
            Op::SelectPositive(c, a, b) => {
                let (c, a, b) = (o(c), o(a), o(b));
                quote!(if #c > 0.0 { #a } else { #b })
            }
        };
        let t = temp(i as ValueId);
        statements.push(quote!(let #t = #expr;));
    }
    for (store, v) in &kernel.stores {
        let value = operand(plan, kernel, *v);
        let target = match *store {
            Store::Mass(r, c) => index2(quote!(mass), r, c),
            Store::Stiffness(r, c) => index2(quote!(stiffness), r, c),
            Store::Damping(r, c) => index2(quote!(damping), r, c),
            Store::Force(r) => {
                let r = Literal::usize_unsuffixed(r);
                quote!(out.forces[#r])
            }
            Store::Solution(r) => {
                let r = Literal::usize_unsuffixed(r);
                quote!(x[#r])
            }
            Store::Output(r) => {
                let r = Literal::usize_unsuffixed(r);
                quote!(out[#r])
            }
            Store::Precomputed(i) => {
                let i = Literal::usize_unsuffixed(i);
                quote!(pre[#i])
            }
        };
        statements.push(quote!(#target = #value;));
    }
    quote!(#(#statements)*)
}

/// Where a printer is in a kernel's stage marks ([`Kernel::stages`]).
#[derive(Default)]
pub(super) struct StageCursor {
    /// Marks passed.
    next: usize,
    /// The stage of the current instruction, and the last one commented.
    current: Option<usize>,
    commented: Option<usize>,
}

impl StageCursor {
    /// The name of instruction `i`'s stage if `op` is the first printed statement of it
    /// (constants, loads and call results are printed inline: no statement of their own).
    pub(super) fn first_statement<'k>(
        &mut self,
        kernel: &'k Kernel,
        i: usize,
        op: &Op,
    ) -> Option<&'k str> {
        while self.next < kernel.stages.len() && kernel.stages[self.next].1 as usize <= i {
            self.current = Some(self.next);
            self.next += 1;
        }
        let inline = matches!(
            op,
            Op::Constant(_) | Op::Load(_) | Op::TableOutput { .. } | Op::TyreOutput { .. }
        );
        if inline || self.current == self.commented {
            return None;
        }
        self.commented = self.current;
        self.current.map(|k| kernel.stages[k].0.as_str())
    }
}

/// A name as one line of a comment.
fn one_line(name: &str) -> String {
    name.replace(['\n', '\r'], " ")
}

fn index2(name: TokenStream, r: usize, c: usize) -> TokenStream {
    let (r, c) = (Literal::usize_unsuffixed(r), Literal::usize_unsuffixed(c));
    quote!(out.#name[#r][#c])
}

fn field_type(shape: &[usize]) -> TokenStream {
    let mut ty = quote!(f64);
    for &n in shape.iter().rev() {
        let n = Literal::usize_unsuffixed(n);
        ty = quote!([#ty; #n]);
    }
    ty
}

fn field_value(shape: &[usize], values: &[f64]) -> TokenStream {
    match shape.split_first() {
        None => float(values[0]),
        Some((&n, rest)) => {
            let stride: usize = rest.iter().product();
            let items = (0..n).map(|i| field_value(rest, &values[i * stride..(i + 1) * stride]));
            quote!([#(#items),*])
        }
    }
}

fn index_module(name: &str, doc: &str, constants: &[super::plan::IndexConstant]) -> TokenStream {
    let module = format_ident!("{}", name);
    let items = constants.iter().map(|c| {
        let n = upper_ident(&c.name);
        let v = Literal::usize_unsuffixed(c.value);
        quote!(pub const #n: usize = #v;)
    });
    quote! {
        #[doc = #doc]
        pub mod #module { #(#items)* }
    }
}

/// A road configuration as a Rust literal, and its kind's name (for docs and messages).
fn road_config(config: &RoadConfig) -> (&'static str, TokenStream) {
    let regions = |regions: &[FrictionRegion]| {
        if regions.is_empty() {
            return quote!(Vec::new());
        }
        let items = regions.iter().map(|r| {
            let [x0, x1, y0, y1, mu] =
                [r.x_min, r.x_max, r.y_min, r.y_max, r.mu].map(float_or_infinity);
            quote! {
                vdyn_runtime::road::FrictionRegion {
                    x_min: #x0, x_max: #x1, y_min: #y0, y_max: #y1, mu: #mu,
                }
            }
        });
        quote!(vec![#(#items),*])
    };
    let path = |p: &std::path::Path| {
        let name = p.to_string_lossy().into_owned();
        quote!(std::path::PathBuf::from(#name))
    };
    match config {
        RoadConfig::Flat {
            height0,
            slope,
            bank,
            mu,
            regions: r,
            triangle_size,
        } => {
            let [h, s, b, mu, ts] = [*height0, *slope, *bank, *mu, *triangle_size].map(float);
            let r = regions(r);
            (
                "flat",
                quote!(RoadConfig::Flat {
                    height0: #h, slope: #s, bank: #b, mu: #mu,
                    regions: #r, triangle_size: #ts,
                }),
            )
        }
        RoadConfig::Ramp {
            height0,
            x0,
            length,
            height,
            mu,
            regions: r,
            triangle_size,
        }
        | RoadConfig::Bump {
            height0,
            x0,
            length,
            height,
            mu,
            regions: r,
            triangle_size,
        } => {
            let [h0, x0, l, h, mu, ts] =
                [*height0, *x0, *length, *height, *mu, *triangle_size].map(float);
            let r = regions(r);
            let (kind, variant) = match config {
                RoadConfig::Ramp { .. } => ("ramp", quote!(Ramp)),
                _ => ("bump", quote!(Bump)),
            };
            (
                kind,
                quote!(RoadConfig::#variant {
                    height0: #h0, x0: #x0, length: #l, height: #h, mu: #mu,
                    regions: #r, triangle_size: #ts,
                }),
            )
        }
        RoadConfig::Cleat {
            height0,
            x0,
            length,
            height,
            edge,
            mu,
            regions: r,
            triangle_size,
        } => {
            let [h0, x0, l, h, e, mu, ts] =
                [*height0, *x0, *length, *height, *edge, *mu, *triangle_size].map(float);
            let r = regions(r);
            (
                "cleat",
                quote!(RoadConfig::Cleat {
                    height0: #h0, x0: #x0, length: #l, height: #h, edge: #e, mu: #mu,
                    regions: #r, triangle_size: #ts,
                }),
            )
        }
        RoadConfig::Sine {
            height0,
            x0,
            amplitude,
            wavelength,
            amplitude_y,
            wavelength_y,
            mu,
            regions: r,
            triangle_size,
        } => {
            let [h0, x0, a, w, ay, wy, mu, ts] = [
                *height0,
                *x0,
                *amplitude,
                *wavelength,
                *amplitude_y,
                *wavelength_y,
                *mu,
                *triangle_size,
            ]
            .map(float);
            let r = regions(r);
            (
                "sine",
                quote!(RoadConfig::Sine {
                    height0: #h0, x0: #x0, amplitude: #a, wavelength: #w,
                    amplitude_y: #ay, wavelength_y: #wy, mu: #mu,
                    regions: #r, triangle_size: #ts,
                }),
            )
        }
        RoadConfig::HeightGrid {
            path: p,
            interpolation,
            mu,
            regions: r,
            triangle_size,
        } => {
            let p = path(p);
            let interpolation = match interpolation {
                GridInterpolation::Bilinear => quote!(Bilinear),
                GridInterpolation::Bicubic => quote!(Bicubic),
            };
            let [mu, ts] = [*mu, *triangle_size].map(float);
            let r = regions(r);
            (
                "height grid",
                quote!(RoadConfig::HeightGrid {
                    path: #p,
                    interpolation: vdyn_runtime::road::GridInterpolation::#interpolation,
                    mu: #mu, regions: #r, triangle_size: #ts,
                }),
            )
        }
        RoadConfig::Mesh {
            obj,
            mu,
            materials,
            regions: r,
            cell_size,
        } => {
            let p = path(obj);
            let mu = float(*mu);
            let materials = materials.iter().map(|(n, m)| {
                let m = float(*m);
                quote!((#n.to_string(), #m))
            });
            let cell = match cell_size {
                Some(c) => {
                    let c = float(*c);
                    quote!(Some(#c))
                }
                None => quote!(None),
            };
            let r = regions(r);
            (
                "mesh",
                quote!(RoadConfig::Mesh {
                    obj: #p, mu: #mu, materials: vec![#(#materials),*],
                    regions: #r, cell_size: #cell,
                }),
            )
        }
        RoadConfig::Crg {
            path: p,
            placement,
            nan_fill,
            mu,
            regions: r,
            triangle_size,
        } => {
            let p = path(p);
            let [dx, dy, dz, dphi] =
                [placement.dx, placement.dy, placement.dz, placement.dphi].map(float);
            let fill = match nan_fill {
                CrgNanFill::KeepLast => quote!(vdyn_runtime::road::CrgNanFill::KeepLast),
                CrgNanFill::Value(v) => {
                    let v = float(*v);
                    quote!(vdyn_runtime::road::CrgNanFill::Value(#v))
                }
            };
            let [mu, ts] = [*mu, *triangle_size].map(float);
            let r = regions(r);
            (
                "OpenCRG",
                quote!(RoadConfig::Crg {
                    path: #p,
                    placement: vdyn_runtime::road::CrgPlacement {
                        dx: #dx, dy: #dy, dz: #dz, dphi: #dphi,
                    },
                    nan_fill: #fill, mu: #mu, regions: #r, triangle_size: #ts,
                }),
            )
        }
    }
}

/// `file` relative to the folder `dir` (both made absolute first), with forward slashes: the
/// `include_bytes!` path of a road file in a module written to `dir`.
pub fn relative_path(dir: &Path, file: &Path) -> Result<String, CodegenError> {
    let absolute = |p: &Path| {
        p.canonicalize()
            .map_err(|e| CodegenError::Road(format!("road: {}: {e}", p.display())))
    };
    let (dir, file) = (absolute(dir)?, absolute(file)?);
    let (d, f): (Vec<_>, Vec<_>) = (dir.components().collect(), file.components().collect());
    let common = d.iter().zip(&f).take_while(|(a, b)| a == b).count();
    let mut parts: Vec<String> = vec!["..".to_string(); d.len() - common];
    parts.extend(
        f[common..]
            .iter()
            .map(|c| c.as_os_str().to_string_lossy().into_owned()),
    );
    Ok(parts.join("/"))
}

/// `N_VALUES`, `FOLDED_VALUES` and `Parameters::from_values`: the parameters from a model
/// file's numbers in the layout of [`Plan::parameter_layout`] (one layout for both printers).
fn from_values(plan: &Plan) -> Result<TokenStream, CodegenError> {
    let layout = plan.parameter_layout();
    let n = Literal::usize_unsuffixed(layout.len());
    let folded: Vec<Literal> = plan
        .folded_values()
        .into_iter()
        .map(Literal::usize_unsuffixed)
        .collect();
    let nfolded = Literal::usize_unsuffixed(folded.len());
    let mut reads = Vec::new();
    for f in &plan.parameters {
        let name = format_ident!("{}", f.name);
        let read = match f.shape.len() {
            0 => quote!(v.scalar()),
            1 => quote!(v.array()),
            2 => quote!(v.matrix()),
            _ => {
                return Err(CodegenError::Unsupported(format!(
                    "parameter field `{}` has {} dimensions",
                    f.name,
                    f.shape.len()
                )))
            }
        };
        reads.push(quote!(p.#name = #read;));
    }
    for t in &plan.tables {
        let name = format_ident!("{}", t.name);
        let key = &t.name;
        reads.push(quote!(p.#name = v.table(&p.#name, #key)?;));
    }
    for t in &plan.tyres {
        let name = format_ident!("{}", t.name);
        let setup = format_ident!("{}_setup", t.name);
        let key = &t.name;
        reads.push(quote! {
            v.tyre(&mut p.#name, #key)?;
            p.#setup.offset = v.vector();
            p.#setup.spin_axis = v.vector();
        });
    }
    let mutable = if reads.is_empty() {
        quote!()
    } else {
        quote!(mut)
    };
    let reader = if reads.is_empty() {
        quote!(let _ = v;)
    } else {
        quote!()
    };
    Ok(quote! {
        /// Number of run-time parameter values ([`Parameters::from_values`]; the layout of
        /// `Plan::parameter_layout`: parameter fields row-major, per table its axes' start and
        /// step and its coefficients, per tyre its Magic Formula numbers, offset and spin axis).
        pub const N_VALUES: usize = #n;
        /// Indices of the values this module folded (exactly zero in the model file it was
        /// generated from, read by no kernel): structure, zero in every parameter set it takes.
        pub const FOLDED_VALUES: [usize; #nfolded] = [#(#folded),*];

        impl Parameters {
            /// The parameters of a model file of this structure from its numbers
            /// (`Plan::parameter_values`, [`N_VALUES`] of them; the road stays the model
            /// file's, `Simulation::set_road` swaps it). A length mismatch, a non-zero folded
            /// entry or a table whose coefficients do not fit its grid is an error. Builds
            /// tables and tyres (allocates): call it when a simulation is built, not per step.
            pub fn from_values(
                values: &[f64],
            ) -> Result<Parameters, vdyn_runtime::parameter_values::ParameterValuesError> {
                let #mutable v = vdyn_runtime::parameter_values::ValueReader::new(
                    values, N_VALUES, &FOLDED_VALUES,
                )?;
                #reader
                let #mutable p = Parameters::default();
                #(#reads)*
                Ok(p)
            }
        }
    })
}

/// The module of one plan whose road (if any) has no file; see [`print_in`].
pub fn print(plan: &Plan) -> Result<RustSources, CodegenError> {
    print_in(plan, None)
}

/// The module of one plan, to be written into the folder `module_dir` (`generated/src`): a
/// road file is embedded by `include_bytes!` relative to it (required when the road has a
/// file), the table data file ([`RustSources::tables`]) is written next to the module.
pub fn print_in(plan: &Plan, module_dir: Option<&Path>) -> Result<RustSources, CodegenError> {
    let nq = Literal::usize_unsuffixed(plan.nq);
    let ni = Literal::usize_unsuffixed(plan.ni);
    let fingerprint =
        syn::LitInt::new(&format!("0x{:016x}", plan.fingerprint()), Span::call_site());
    let fingerprint_doc = " The plan fingerprint (`Plan::fingerprint`: vdyn-gen's version and everything \
                           the module and its table data are made of): what `vdyn sim` compares with \
                           the model file's lowered now.";
    let structure_fingerprint = syn::LitInt::new(
        &format!("0x{:016x}", plan.structure_fingerprint()),
        Span::call_site(),
    );
    let from_values = from_values(plan)?;
    let model_doc = format!(
        " The `{}` model, compiled by vdyn-gen (DESIGN §5): straight-line kernels over \
         fixed-size arrays, no heap, no panics. The model's numbers are loads from \
         [`Parameters`], built from a model file's values by [`Parameters::from_values`]: a \
         model of the same [`STRUCTURE_FINGERPRINT`] runs on this module without \
         regeneration; entries that are exactly zero in the model file are structural and \
         folded ([`FOLDED_VALUES`]).",
        plan.model
    );
    let coordinates = index_module(
        "coordinate",
        " Indices of the generalised coordinates in `q`.",
        &plan.coordinates,
    );
    let inputs = index_module("input", " Indices of the inputs.", &plan.inputs);
    let no = Literal::usize_unsuffixed(plan.outputs.len());
    let output_constants: Vec<super::plan::IndexConstant> = plan
        .outputs
        .iter()
        .enumerate()
        .map(|(value, c)| super::plan::IndexConstant {
            name: super::parameters::identifier(&c.name),
            value,
        })
        .collect();
    let output_module = index_module(
        "output",
        " Indices of the output channels of [`outputs`] (empty: the model is not a vehicle).",
        &output_constants,
    );
    let output_names = plan.outputs.iter().map(|c| &c.name);
    let output_units = plan.outputs.iter().map(|c| &c.unit);
    let coordinate_names = plan.coordinates.iter().map(|c| c.name.to_ascii_uppercase());
    let input_names = plan.inputs.iter().map(|c| c.name.as_str());
    let body_names = plan.bodies.iter().map(String::as_str);
    let nb = Literal::usize_unsuffixed(plan.bodies.len());
    let fields = plan.parameters.iter().map(|f| {
        let name = format_ident!("{}", f.name);
        let ty = field_type(&f.shape);
        let doc = format!(" {}", f.doc);
        quote!(#[doc = #doc] pub #name: #ty,)
    });
    let table_fields = plan.tables.iter().map(|t| {
        let name = format_ident!("{}", t.name);
        let doc = format!(" {}", t.doc);
        quote!(#[doc = #doc] pub #name: Table,)
    });
    let table_statics = if plan.tables.is_empty() {
        quote!()
    } else {
        let file = tables_file(&super::parameters::identifier(&plan.model));
        let doc = format!(
            " The fitted spline coefficients of the tables, in field order: `{file}`, written \
             by vdyn-gen with this module (layout: `vdyn_runtime::table_data`)."
        );
        let n = Literal::usize_unsuffixed(plan.tables.len());
        let lengths = plan
            .tables
            .iter()
            .map(|t| Literal::usize_unsuffixed(t.coefficients.len()));
        quote! {
            #[doc = #doc]
            static TABLE_DATA: &[u8] = include_bytes!(#file);
            /// Coefficients of each table in [`TABLE_DATA`] (`Table::coefficients` layout).
            const TABLE_LENGTHS: [usize; #n] = [#(#lengths),*];
        }
    };
    let table_decode = if plan.tables.is_empty() {
        quote!()
    } else {
        quote! {
            // decoded here, when the parameters are built, never on the step path
            let mut coefficients = vdyn_runtime::table_data::decode(TABLE_DATA, &TABLE_LENGTHS)
                .expect("vdyn-gen writes the table data with its module");
        }
    };
    let table_defaults = plan.tables.iter().enumerate().map(|(k, t)| {
        let name = format_ident!("{}", t.name);
        let k = Literal::usize_unsuffixed(k);
        let axes = t.axes.iter().map(|(n, start, step, len)| {
            let (start, step) = (float(*start), float(*step));
            let len = Literal::usize_unsuffixed(*len);
            quote!((#n, #start, #step, #len))
        });
        let outputs = t.outputs.iter();
        // the model option `extrapolate` (DESIGN §3), printed only when not the default
        let extrapolation = match t.extrapolation {
            Extrapolation::Linear => quote!(),
            Extrapolation::Clamp => quote!(.with_extrapolation(Extrapolation::Clamp)),
            Extrapolation::Error => quote!(.with_extrapolation(Extrapolation::Error)),
        };
        quote!(#name: embedded_table(
            &[#(#axes),*], &[#(#outputs),*], std::mem::take(&mut coefficients[#k]),
        )#extrapolation,)
    });
    let table_helper = if plan.tables.is_empty() {
        quote!()
    } else {
        quote! {
            /// A table from coefficients vdyn-gen fitted and embedded (no file is read).
            fn embedded_table(
                axes: &[(&str, f64, f64, usize)],
                outputs: &[&str],
                coefficients: Vec<f64>,
            ) -> Table {
                let axes = axes
                    .iter()
                    .map(|&(name, start, step, len)| Axis { name: name.to_string(), start, step, len })
                    .collect();
                let outputs = outputs.iter().map(|s| s.to_string()).collect();
                Table::from_coefficients(axes, outputs, coefficients)
                    .expect("vdyn-gen embeds the coefficients of a valid table")
            }
        }
    };
    let table_use = if plan.tables.is_empty() {
        quote!()
    } else {
        let extrapolation = plan
            .tables
            .iter()
            .any(|t| t.extrapolation != Extrapolation::Linear)
            .then(|| quote!(Extrapolation,));
        quote!(
            use vdyn_runtime::table::{Axis, #extrapolation Table, TableValue};
        )
    };
    let tyre_fields = plan.tyres.iter().map(|t| {
        let name = format_ident!("{}", t.name);
        let setup = format_ident!("{}_setup", t.name);
        let doc = format!(" {}", t.doc);
        let setup_doc = format!(
            " Side, use mode, contact method and geometry of `{}`.",
            t.name
        );
        quote! {
            #[doc = #doc] pub #name: MagicFormula,
            #[doc = #setup_doc] pub #setup: TyreSetup,
        }
    });
    let tyre_statics = plan.tyre_files.iter().enumerate().map(|(k, f)| {
        let name = upper_ident(&format!("tyre_file_{k}"));
        let doc = format!(
            " The property file `{}`, embedded (parsed at `Default`).",
            f.name
        );
        let text = &f.text;
        quote!(#[doc = #doc] static #name: &str = #text;)
    });
    let tyre_defaults = plan.tyres.iter().map(|t| {
        let name = format_ident!("{}", t.name);
        let setup = format_ident!("{}_setup", t.name);
        let file = upper_ident(&format!("tyre_file_{}", t.file));
        let file_name = &plan.tyre_files[t.file].name;
        let mirror = t.mirror;
        let code = Literal::i64_unsuffixed(t.use_mode);
        let [ox, oy, oz] = t.offset.map(float);
        let [ax, ay, az] = t.spin_axis.map(float);
        let contact = match t.contact {
            ContactMethod::SinglePoint => quote!(ContactMethod::SinglePoint),
            ContactMethod::Enveloping => quote!(ContactMethod::Enveloping),
        };
        quote! {
            #name: embedded_tyre(#file, #file_name),
            #setup: TyreSetup {
                mirror: #mirror,
                use_mode: UseMode::from_code(#code).expect("vdyn-gen embeds a valid use mode"),
                contact: #contact,
                offset: Vector3::new(#ox, #oy, #oz),
                spin_axis: Vector3::new(#ax, #ay, #az),
            },
        }
    });
    let relaxed = plan.relaxation_states();
    let (road_field, road_default, tyre_helper, tyre_use) = match &plan.road {
        None => (quote!(), quote!(), quote!(), quote!()),
        Some(r) => {
            let (kind, config) = road_config(&r.config);
            let road_doc =
                format!(" The road the tyres run on ({kind}); `Simulation::set_road` swaps it.");
            let road = match &r.file {
                None => {
                    let expect = format!("vdyn-gen embeds a valid {kind} road");
                    quote!(build(&#config).expect(#expect))
                }
                Some(file) => {
                    let dir = module_dir.ok_or_else(|| {
                        CodegenError::Print(
                            "a road file is embedded relative to the module: print with the \
                             module's folder"
                                .into(),
                        )
                    })?;
                    let include = relative_path(dir, &file.path)?;
                    let expect = format!("vdyn-gen embeds a {kind} road file it has built");
                    quote! {
                        vdyn_runtime::road::build_embedded(&#config, include_bytes!(#include))
                            .expect(#expect)
                    }
                }
            };
            let road_use = match &r.file {
                None => quote!(
                    use vdyn_runtime::road::{build, RoadConfig};
                ),
                Some(_) => quote!(
                    use vdyn_runtime::road::RoadConfig;
                ),
            };
            let steady = plan.tyres.iter().any(|t| t.relaxation.is_none());
            let calls = match (steady, relaxed > 0) {
                (true, false) => quote!(tyre_call, TyreSetup),
                (false, true) => quote!(tyre_call_relaxed, TyreSetup),
                _ => quote!(tyre_call, tyre_call_relaxed, TyreSetup),
            };
            (
                quote!(#[doc = #road_doc] pub road: RoadSurface,),
                quote! {
                    road: RoadSurface(std::sync::Arc::from(#road)),
                },
                quote! {
                    /// A Magic Formula from embedded `.tir` text: parsed once at `Default`
                    /// (start-up; the step reads no file and parses nothing). vdyn-gen parsed
                    /// the same text when it generated this module.
                    fn embedded_tyre(text: &str, name: &str) -> MagicFormula {
                        let params = TyreParams::from_str(text, std::path::Path::new(name))
                            .expect("vdyn-gen embeds a property file it has parsed");
                        MagicFormula::new(params)
                    }
                },
                quote! {
                    use vdyn_runtime::contact::ContactMethod;
                    use vdyn_runtime::nalgebra::Vector3;
                    use vdyn_runtime::road::RoadSurface;
                    #road_use
                    use vdyn_runtime::tyre::{MagicFormula, TyreParams, UseMode};
                    use vdyn_runtime::tyre_force::{#calls};
                },
            )
        }
    };
    let defaults = plan.parameters.iter().map(|f| {
        let name = format_ident!("{}", f.name);
        let v = field_value(&f.shape, &f.values);
        quote!(#name: #v,)
    });
    let pattern = plan.mass_pattern.iter().map(|&(r, c)| {
        let (r, c) = (Literal::usize_unsuffixed(r), Literal::usize_unsuffixed(c));
        quote!((#r, #c))
    });
    let npattern = Literal::usize_unsuffixed(plan.mass_pattern.len());
    let nprecomputed = Literal::usize_unsuffixed(plan.precomputed);
    let (dt, tol) = (float(plan.dt), float(plan.tolerance));
    let max_it = Literal::usize_unsuffixed(plan.max_iterations);
    let max_halvings = Literal::usize_unsuffixed(plan.max_halvings);
    // Slip relaxation states (tyres that have them): evaluate advances them inside a step
    // (`step_dt`), the outputs kernel reads the committed ones.
    let (evaluate_relaxation, outputs_relaxation) = if relaxed > 0 {
        (
            quote!(relaxation: &mut [RelaxationState; NR], step_dt: Option<f64>,),
            quote!(relaxation: &[RelaxationState; NR],),
        )
    } else {
        (quote!(), quote!())
    };
    let mut comments = Vec::new();
    let kernels: Vec<TokenStream> = plan
        .kernels
        .iter()
        .map(|k| {
            let name = format_ident!("{}", k.name);
            let doc = format!(" {}", k.doc);
            let flops = format!(" {} floating-point operations.", k.flops());
            let body = kernel_body(plan, k, &mut comments);
            let arguments = match k.kind {
                KernelKind::Precompute => quote! {
                    p: &Parameters,
                    pre: &mut Precomputed,
                },
                // a stage kernel writes a subset of `evaluate`'s entries: same signature
                KernelKind::Evaluate | KernelKind::Stage(_) => quote! {
                    p: &Parameters,
                    pre: &Precomputed,
                    q: &[f64; NQ],
                    qd: &[f64; NQ],
                    inputs: &[InputSample; NI],
                    out: &mut Matrices,
                    #evaluate_relaxation
                },
                KernelKind::TangentSolve => quote! {
                    m: &Matrices,
                    dt: f64,
                    rhs: &[f64; NQ],
                    x: &mut [f64; NQ],
                },
                KernelKind::Outputs => quote! {
                    p: &Parameters,
                    q: &[f64; NQ],
                    qd: &[f64; NQ],
                    qdd: &[f64; NQ],
                    inputs: &[InputSample; NI],
                    out: &mut [f64; NO],
                    #outputs_relaxation
                },
            };
            quote! {
                #[doc = #doc]
                #[doc = ""]
                #[doc = #flops]
                #[allow(unused_variables)]
                #[inline(never)]
                pub fn #name(#arguments) {
                    #body
                }
            }
        })
        .collect();
    let table_names: Vec<Ident> = plan
        .tables
        .iter()
        .map(|t| format_ident!("{}", t.name))
        .collect();
    let nr = Literal::usize_unsuffixed(relaxed);
    let impls = model_impls(plan, &table_names);
    let tokens = quote! {
        #![doc = #model_doc]
        #![allow(clippy::all, clippy::pedantic, unused_parens)]

        use vdyn_runtime::compiled::{CompiledKernels, CompiledModel};
        use vdyn_runtime::tyre_force::RelaxationState;
        use vdyn_runtime::InputSample;
        #table_use
        #tyre_use

        #[doc = #fingerprint_doc]
        pub const FINGERPRINT: u64 = #fingerprint;
        /// The structure fingerprint (`Plan::structure_fingerprint`: what the code is
        /// specialised on, not the numbers): `vdyn sim` runs a model file on this module when
        /// its structure fingerprint is this one, with the file's numbers
        /// ([`Parameters::from_values`]).
        pub const STRUCTURE_FINGERPRINT: u64 = #structure_fingerprint;
        /// Number of generalised coordinates.
        pub const NQ: usize = #nq;
        /// Number of inputs.
        pub const NI: usize = #ni;
        /// Time step of the model file (s).
        pub const DT: f64 = #dt;
        /// Number of output channels of [`outputs`].
        pub const NO: usize = #no;
        /// Names of the output channels (ISO 8855 signals of the maneuver CSV).
        pub const OUTPUT_NAMES: [&str; NO] = [#(#output_names),*];
        /// SI units of the output channels.
        pub const OUTPUT_UNITS: [&str; NO] = [#(#output_units),*];
        /// Number of tyres with slip relaxation (the states in `State::relaxation`).
        pub const NR: usize = #nr;
        /// Newton iteration bound of the model file.
        pub const MAX_ITERATIONS: usize = #max_it;
        /// Newton tolerance on `‖Δq‖∞` of the model file.
        pub const TOLERANCE: f64 = #tol;
        /// Step recovery of the model file: halvings of `dt` a failed step is retried with.
        pub const MAX_HALVINGS: usize = #max_halvings;
        /// Structural non-zeros of `M` (row, column), both triangles.
        pub const MASS_PATTERN: [(usize, usize); #npattern] = [#(#pattern),*];

        #coordinates
        /// The names of `coordinate`'s constants by index (for error messages).
        pub const COORDINATE_NAMES: [&str; NQ] = [#(#coordinate_names),*];
        /// The model file's input names by index (for error messages).
        pub const INPUT_NAMES: [&str; NI] = [#(#input_names),*];
        /// Number of bodies (the entries of `Parameters::mass` and `Parameters::inertia`).
        pub const NB: usize = #nb;
        /// The model file's body names by index (for error messages).
        pub const BODY_NAMES: [&str; NB] = [#(#body_names),*];
        #inputs
        #output_module

        /// The model's numbers; `Default` is the model file.
        #[derive(Debug, Clone)]
        pub struct Parameters { #(#fields)* #(#table_fields)* #(#tyre_fields)* #road_field }

        impl Default for Parameters {
            fn default() -> Self {
                #table_decode
                Parameters { #(#defaults)* #(#table_defaults)* #(#tyre_defaults)* #road_default }
            }
        }

        #from_values
        #table_helper
        #table_statics
        #tyre_helper
        #(#tyre_statics)*

        /// `M`, `Q`, `K`, `C` of one evaluation. Entries outside the structural pattern are
        /// never written: they stay as `Default` made them, zero.
        pub type Matrices = vdyn_runtime::compiled::Matrices<NQ>;

        /// Number of parameter-only values `precompute` computes once per parameter set.
        pub const NPRECOMPUTED: usize = #nprecomputed;

        /// The parameter-only values of `evaluate` (products of masses, COMs, inertias,
        /// joint origins; constant blocks), from `precompute`.
        pub type Precomputed = [f64; NPRECOMPUTED];

        /// `precompute` into a new array.
        pub fn precomputed(p: &Parameters) -> Precomputed {
            let mut pre = [0.0; NPRECOMPUTED];
            precompute(p, &mut pre);
            pre
        }

        #(#kernels)*

        #impls
    };
    let file: syn::File = syn::parse2(tokens)
        .map_err(|e| CodegenError::Print(format!("the emitted tokens do not parse: {e}")))?;
    let body = stage_comments(&prettyplease::unparse(&file), &comments);
    let tables = (!plan.tables.is_empty()).then(|| {
        let coefficients: Vec<&[f64]> = plan
            .tables
            .iter()
            .map(|t| t.coefficients.as_slice())
            .collect();
        vdyn_runtime::table_data::encode(&coefficients)
    });
    Ok(RustSources {
        module: format!(
            "// @generated by vdyn-gen from {} — do not edit\n{body}",
            plan.source
        ),
        tables,
    })
}

/// The files of one model's Rust module.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RustSources {
    /// `<module>.rs`.
    pub module: String,
    /// `<module>.tables.bin` ([`tables_file`]), the tables' coefficients the module embeds by
    /// `include_bytes!` (layout: `vdyn_runtime::table_data`); `None` when it has no tables.
    pub tables: Option<Vec<u8>>,
}

/// The name of a module's table data file, next to it: `truck.tables.bin`.
pub fn tables_file(module: &str) -> String {
    format!("{module}.tables.bin")
}

/// The module's side of the runtime's generic simulation (`vdyn_runtime::compiled`): the
/// marker type `Model` implementing `CompiledModel`, `CompiledKernels` (and `CompiledRoad`
/// with a road) by forwarding to the kernels, and the aliases `Settings`, `State`,
/// `Simulation`. The step itself (the runtime's one trapezoidal Newton driver,
/// `vdyn_runtime::step_driver::trapezoidal_step`), `Simulation::new` and `Dynamics` are
/// written once there.
fn model_impls(plan: &Plan, table_names: &[Ident]) -> TokenStream {
    let table_clamps = if table_names.is_empty() {
        quote!()
    } else {
        let elements = plan.tables.iter().map(|t| t.element.as_str());
        quote! {
            fn table_clamps(p: &Parameters) -> u64 {
                0 #(+ p.#table_names.clamp_count())*
            }

            fn for_each_table(p: &Parameters, visit: &mut dyn FnMut(&'static str, &Table)) {
                #(visit(#elements, &p.#table_names);)*
            }
        }
    };
    let relaxed = plan.relaxation_states() > 0;
    let (relaxation, step_dt, evaluate_call) = if relaxed {
        (
            quote!(relaxation),
            quote!(step_dt),
            quote!(evaluate(p, pre, q, qd, inputs, out, relaxation, step_dt)),
        )
    } else {
        (
            quote!(_relaxation),
            quote!(_step_dt),
            quote!(evaluate(p, pre, q, qd, inputs, out)),
        )
    };
    let tyre_relaxation = if relaxed {
        let slots = plan.tyres.iter().map(|t| match t.relaxation {
            Some(k) => {
                let k = Literal::usize_unsuffixed(k);
                quote!(Some(#k))
            }
            None => quote!(None),
        });
        quote!(const TYRE_RELAXATION: &'static [Option<usize>] = &[#(#slots),*];)
    } else {
        quote!()
    };
    let road = if plan.road.is_some() {
        quote! {
            impl vdyn_runtime::compiled::CompiledRoad for Model {
                fn road(p: &mut Parameters) -> &mut RoadSurface {
                    &mut p.road
                }
            }
        }
    } else {
        quote!()
    };
    quote! {
        /// This model for the runtime's generic simulation (`vdyn_runtime::compiled`): what
        /// differs between models, forwarded to the kernels above.
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
        pub struct Model;

        impl CompiledModel for Model {
            type Parameters = Parameters;
            type Precomputed = Precomputed;
            const DT: f64 = DT;
            const MAX_ITERATIONS: usize = MAX_ITERATIONS;
            const TOLERANCE: f64 = TOLERANCE;
            const MAX_HALVINGS: usize = MAX_HALVINGS;
            const BODY_NAMES: &'static [&'static str] = &BODY_NAMES;
            const INPUT_NAMES: &'static [&'static str] = &INPUT_NAMES;

            fn precomputed(p: &Parameters) -> Precomputed {
                precomputed(p)
            }

            fn bodies(p: &Parameters) -> (&[f64], &[[f64; 9]]) {
                (&p.mass, &p.inertia)
            }

            #table_clamps
        }

        impl CompiledKernels<NQ, NI, NR> for Model {
            const COORDINATE_NAMES: [&'static str; NQ] = COORDINATE_NAMES;
            const MASS_PATTERN: &'static [(usize, usize)] = &MASS_PATTERN;
            #tyre_relaxation

            fn evaluate(
                p: &Parameters,
                pre: &Precomputed,
                q: &[f64; NQ],
                qd: &[f64; NQ],
                inputs: &[InputSample; NI],
                out: &mut Matrices,
                #relaxation: &mut [RelaxationState; NR],
                #step_dt: Option<f64>,
            ) {
                #evaluate_call
            }

            fn tangent_solve(m: &Matrices, dt: f64, rhs: &[f64; NQ], x: &mut [f64; NQ]) {
                tangent_solve(m, dt, rhs, x)
            }
        }

        #road

        /// Integrator settings (`Default`: the model file's).
        pub type Settings = vdyn_runtime::compiled::Settings<Model>;

        /// The integrator state at time `t`.
        pub type State = vdyn_runtime::compiled::State<NQ, NR>;

        /// The model ready to step: parameters, settings, state and workspace
        /// (`Simulation::new`, `step`, `set_parameters`, the `Dynamics` impl).
        pub type Simulation = vdyn_runtime::compiled::Simulation<Model, NQ, NI, NR>;
    }
}

/// The text every module with a road carries (its `CompiledRoad` impl, printed above): how
/// [`LibModule::from_source`] tells a checked-in module's road without its model.
pub const ROAD_IMPL: &str = "impl vdyn_runtime::compiled::CompiledRoad for Model";

/// A module of `generated/src/lib.rs`: its name and whether it has a road (tyres), so the
/// registry can run it on another road.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LibModule {
    pub name: String,
    pub has_road: bool,
}

impl LibModule {
    /// The module `name` whose printed text is `source`.
    pub fn from_source(name: &str, source: &str) -> LibModule {
        LibModule {
            name: name.to_string(),
            has_road: source.contains(ROAD_IMPL),
        }
    }
}

/// `generated/src/lib.rs` for the given modules (sorted by name by the caller).
pub fn print_lib(modules: &[LibModule]) -> Result<String, CodegenError> {
    let items = modules.iter().map(|m| {
        let name = format_ident!("{}", m.name);
        // `cargo fmt` must not touch generated modules: the freshness test compares bytes.
        quote!(#[rustfmt::skip] pub mod #name;)
    });
    let doc = " vdyn-generated: the checked-in output of vdyn-gen for `models/*.yaml`, one module \
               per model (DESIGN §1, §5). Never edited by hand: `cargo run -p vdyn-gen -- \
               models/X.yaml` rewrites `src/x.rs`, its table data file `src/x.tables.bin` \
               (when the model has tables) and this file.";
    let fingerprints = modules.iter().map(|m| {
        let (key, name) = (&m.name, format_ident!("{}", m.name));
        quote!(#key => Some(super::#name::FINGERPRINT),)
    });
    // one line per model: the slices-to-arrays conversion is written once in the runtime
    // (`vdyn_runtime::compiled::Simulation::from_slices`)
    let simulations = modules.iter().map(|m| {
        let (key, name) = (&m.name, format_ident!("{}", m.name));
        quote!(#key => Some(super::#name::Simulation::from_slices(t, q, qd, inputs)),)
    });
    let structures = modules.iter().map(|m| {
        let (key, name) = (&m.name, format_ident!("{}", m.name));
        quote!(#key => Some(super::#name::STRUCTURE_FINGERPRINT),)
    });
    let from_values = modules.iter().map(|m| {
        let (key, name) = (&m.name, format_ident!("{}", m.name));
        let road = if m.has_road {
            quote! {
                let p = match road {
                    Some(road) => super::#name::Parameters { road, ..p },
                    None => p,
                };
            }
        } else {
            quote!(let _ = road;)
        };
        quote! {
            #key => Some(
                super::#name::Parameters::from_values(values)
                    .map_err(|e| invalid_values(#key, e))
                    .and_then(|p| {
                        #road
                        super::#name::Simulation::from_slices_with_settings(
                            p,
                            super::#name::Settings::from_model_file(
                                settings.dt,
                                settings.max_iterations,
                                settings.tolerance,
                                settings.max_halvings,
                            ),
                            t, q, qd, inputs,
                        )
                    }),
            ),
        }
    });
    let on_roads = modules.iter().map(|m| {
        let (key, name) = (&m.name, format_ident!("{}", m.name));
        if m.has_road {
            quote! {
                #key => Some(super::#name::Simulation::from_slices_with(
                    super::#name::Parameters { road, ..Default::default() },
                    t, q, qd, inputs,
                )),
            }
        } else {
            let why = format!(
                "generated module `{}` has no road (no tyres) to replace",
                m.name
            );
            quote!(#key => Some(Err(SolverError::InvalidModel(#why.into()))),)
        }
    });
    let tokens = quote! {
        #![doc = #doc]
        #(#items)*

        pub use registry::{fingerprint, simulation, simulation_on_road};
        pub use registry::{simulation_from_values, structure_fingerprint};

        /// Generated models by module name.
        #[rustfmt::skip]
        mod registry {
        use vdyn_runtime::compiled::StepSettings;
        use vdyn_runtime::parameter_values::ParameterValuesError;
        use vdyn_runtime::road::RoadSurface;
        use vdyn_runtime::{Dynamics, InputSample, SolverError};

        /// The structure fingerprint of a model's module (`STRUCTURE_FINGERPRINT`; `None`: not
        /// generated): a model whose plan has it runs on the module with its own numbers
        /// ([`simulation_from_values`]).
        pub fn structure_fingerprint(module: &str) -> Option<u64> {
            match module {
                #(#structures)*
                _ => None,
            }
        }

        /// A generated model at `t, q, q̇` with the numbers of a model file of its structure:
        /// its parameter values (`Plan::parameter_values`, `Parameters::from_values`), its
        /// road (`None`: the module's own; a module without tyres has none) and its
        /// integrator settings (`None`: no module of that name).
        #[allow(clippy::too_many_arguments)]
        pub fn simulation_from_values(
            module: &str,
            values: &[f64],
            road: Option<RoadSurface>,
            settings: StepSettings,
            t: f64,
            q: &[f64],
            qd: &[f64],
            inputs: &[InputSample],
        ) -> Option<Result<Box<dyn Dynamics>, SolverError>> {
            match module {
                #(#from_values)*
                _ => None,
            }
        }

        fn invalid_values(module: &str, e: ParameterValuesError) -> SolverError {
            SolverError::InvalidModel(format!("generated module `{module}`: {e}"))
        }

        /// The plan fingerprint a model's module was generated from (`FINGERPRINT`; `None`: not
        /// generated), for freshness checks.
        pub fn fingerprint(module: &str) -> Option<u64> {
            match module {
                #(#fingerprints)*
                _ => None,
            }
        }

        /// A generated model with its default parameters and settings at `t, q, q̇`
        /// (`None`: no module of that name).
        pub fn simulation(
            module: &str,
            t: f64,
            q: &[f64],
            qd: &[f64],
            inputs: &[InputSample],
        ) -> Option<Result<Box<dyn Dynamics>, SolverError>> {
            match module {
                #(#simulations)*
                _ => None,
            }
        }

        /// A generated model with its default parameters and settings on `road` instead of
        /// its own (the road is run-time data, `Simulation::set_road`) at `t, q, q̇`
        /// (`None`: no module of that name; an error: the module has no road).
        pub fn simulation_on_road(
            module: &str,
            road: RoadSurface,
            t: f64,
            q: &[f64],
            qd: &[f64],
            inputs: &[InputSample],
        ) -> Option<Result<Box<dyn Dynamics>, SolverError>> {
            match module {
                #(#on_roads)*
                _ => None,
            }
        }
        }
    };
    let file: syn::File = syn::parse2(tokens)
        .map_err(|e| CodegenError::Print(format!("the emitted tokens do not parse: {e}")))?;
    Ok(format!(
        "// @generated by vdyn-gen — do not edit\n{}",
        prettyplease::unparse(&file)
    ))
}
