//! The Rust printer: a [`Plan`] to one formatted module (syn/quote tokens, prettyplease).
//! A printer only: every decision was made in the plan. Deterministic: the same plan gives
//! the same bytes.

use proc_macro2::{Ident, Literal, Span, TokenStream};
use quote::{format_ident, quote};

use super::plan::{Kernel, Load, Op, ParameterField, Plan, Store, ValueId};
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
        _ => {
            let t = temp(v);
            quote!(#t)
        }
    }
}

fn load(plan: &Plan, l: Load) -> TokenStream {
    match l {
        Load::Coordinate(i) => {
            let i = Literal::usize_unsuffixed(i);
            quote!(q[#i])
        }
        Load::Rate(i) => {
            let i = Literal::usize_unsuffixed(i);
            quote!(qd[#i])
        }
        Load::Input { input, order } => {
            let i = Literal::usize_unsuffixed(input);
            let member = match order {
                0 => format_ident!("value"),
                1 => format_ident!("rate"),
                _ => format_ident!("accel"),
            };
            quote!(inputs[#i].#member)
        }
        Load::Parameter { field, flat } => index_path(&plan.parameters[field], flat),
    }
}

fn kernel_body(plan: &Plan, kernel: &Kernel) -> TokenStream {
    let mut statements = Vec::new();
    for (i, op) in kernel.instructions.iter().enumerate() {
        let o = |v: ValueId| operand(plan, kernel, v);
        let expr = match *op {
            Op::Constant(_) | Op::Load(_) => continue,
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
        };
        statements.push(quote!(#target = #value;));
    }
    quote!(#(#statements)*)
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

/// The module text of one plan.
pub fn print(plan: &Plan) -> Result<String, CodegenError> {
    let nq = Literal::usize_unsuffixed(plan.nq);
    let ni = Literal::usize_unsuffixed(plan.ni);
    let model_doc = format!(
        " The `{}` model, compiled by vdyn-gen (DESIGN §5): straight-line kernels over \
         fixed-size arrays, no heap, no panics. Parameters are loads from [`Parameters`] \
         (a sweep needs no regeneration); entries that are exactly zero in the model file are \
         structural and folded.",
        plan.model
    );
    let coordinates = index_module(
        "coordinate",
        " Indices of the generalised coordinates in `q`.",
        &plan.coordinates,
    );
    let inputs = index_module("input", " Indices of the inputs.", &plan.inputs);
    let fields = plan.parameters.iter().map(|f| {
        let name = format_ident!("{}", f.name);
        let ty = field_type(&f.shape);
        let doc = format!(" {}", f.doc);
        quote!(#[doc = #doc] pub #name: #ty,)
    });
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
    let (dt, tol) = (float(plan.dt), float(plan.tolerance));
    let max_it = Literal::usize_unsuffixed(plan.max_iterations);
    let kernels = plan.kernels.iter().map(|k| {
        let name = format_ident!("{}", k.name);
        let doc = format!(" {}", k.doc);
        let flops = format!(" {} floating-point operations.", k.flops());
        let body = kernel_body(plan, k);
        quote! {
            #[doc = #doc]
            #[doc = ""]
            #[doc = #flops]
            #[allow(unused_variables)]
            pub fn #name(
                p: &Parameters,
                q: &[f64; NQ],
                qd: &[f64; NQ],
                inputs: &[InputSample; NI],
                out: &mut Matrices,
            ) {
                #body
            }
        }
    });
    let tokens = quote! {
        #![doc = #model_doc]
        #![allow(clippy::all, clippy::pedantic, unused_parens)]

        use vdyn_runtime::InputSample;

        /// Number of generalised coordinates.
        pub const NQ: usize = #nq;
        /// Number of inputs.
        pub const NI: usize = #ni;
        /// Time step of the model file (s).
        pub const DT: f64 = #dt;
        /// Newton iteration bound of the model file.
        pub const MAX_ITERATIONS: usize = #max_it;
        /// Newton tolerance on `‖Δq‖∞` of the model file.
        pub const TOLERANCE: f64 = #tol;
        /// Structural non-zeros of `M` (row, column), both triangles.
        pub const MASS_PATTERN: [(usize, usize); #npattern] = [#(#pattern),*];

        #coordinates
        #inputs

        /// The model's numbers; `Default` is the model file.
        #[derive(Debug, Clone, PartialEq)]
        pub struct Parameters { #(#fields)* }

        impl Default for Parameters {
            fn default() -> Self {
                Parameters { #(#defaults)* }
            }
        }

        /// `M`, `Q`, `K`, `C` of one evaluation. Entries outside the structural pattern are
        /// never written: they stay as `Default` made them, zero.
        #[derive(Debug, Clone, PartialEq)]
        pub struct Matrices {
            pub mass: [[f64; NQ]; NQ],
            pub forces: [f64; NQ],
            pub stiffness: [[f64; NQ]; NQ],
            pub damping: [[f64; NQ]; NQ],
        }

        impl Default for Matrices {
            fn default() -> Self {
                Matrices {
                    mass: [[0.0; NQ]; NQ],
                    forces: [0.0; NQ],
                    stiffness: [[0.0; NQ]; NQ],
                    damping: [[0.0; NQ]; NQ],
                }
            }
        }

        #(#kernels)*
    };
    let file: syn::File = syn::parse2(tokens)
        .map_err(|e| CodegenError::Print(format!("the emitted tokens do not parse: {e}")))?;
    let body = prettyplease::unparse(&file);
    Ok(format!(
        "// @generated by vdyn-gen from {} — do not edit\n{}",
        plan.source, body
    ))
}

/// `generated/src/lib.rs` for the given module names (sorted by the caller).
pub fn print_lib(modules: &[String]) -> Result<String, CodegenError> {
    let items = modules.iter().map(|m| {
        let name = format_ident!("{}", m);
        quote!(pub mod #name;)
    });
    let doc = " vdyn-generated: the checked-in output of vdyn-gen for `models/*.yaml`, one module \
               per model (DESIGN §1, §5). Never edited by hand: `cargo run -p vdyn-gen -- \
               models/X.yaml` rewrites `src/x.rs` and this file.";
    let tokens = quote! {
        #![doc = #doc]
        #(#items)*
    };
    let file: syn::File = syn::parse2(tokens)
        .map_err(|e| CodegenError::Print(format!("the emitted tokens do not parse: {e}")))?;
    Ok(format!(
        "// @generated by vdyn-gen — do not edit\n{}",
        prettyplease::unparse(&file)
    ))
}
