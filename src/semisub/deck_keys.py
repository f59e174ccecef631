"""Every key of an OpenFAST deck and its fate in semisub's import (issue 41): the key-by-key table.

Each key of each file openfast-io reads for :mod:`semisub.openfast` has exactly one row here:

``read``
    semisub's importer reads it: it becomes a configuration value, or is checked, or is listed
    by the importer's own code when it holds what semisub does not model (those messages say
    more than a generic line can, e.g. ``WaveDirMod``).
``listed``
    semisub does not model it; the importer lists it as left out whenever the deck's value
    differs from the value that makes leaving it out exact (the row's ``neutral``), one line
    naming the file, the key, the value and what is left out (:func:`unmodelled`).
``no effect``
    it cannot change what semisub computes: outputs and file names, the time integration of
    OpenFAST's own solvers, the initial state of a simulation (semisub's responses are
    stationary about the mean), a module's settings whose switch is read (and refused or
    listed) elsewhere, or data semisub takes from another key (named in the row).

A key of a file that this table does not know (a newer OpenFAST) is listed as not read, so a deck
never loses a value silently.  ``docs/openfast-keys.md`` is this table written out
(:func:`markdown`; ``python -m semisub.deck_keys > docs/openfast-keys.md``), and the tests check
that it is current, that every key of the acceptance decks has a row, that every key the importer
reads is a ``read`` row, and that each ``listed`` row is listed when its value moves.
"""

from __future__ import annotations

import ast
import fnmatch
import math
from dataclasses import dataclass
from typing import Any, Iterable, Literal

Fate = Literal["read", "listed", "no effect"]
FATES: tuple[Fate, ...] = ("read", "listed", "no effect")


@dataclass(frozen=True)
class KeyRow:
    """One row of the table: the keys (fnmatch patterns) of one kind of file, their fate, the value
    that makes leaving them out exact (``listed`` rows) and why."""

    kind: str
    patterns: tuple[str, ...]
    fate: Fate
    why: str
    neutral: Any = None

    def matches(self, key: str) -> bool:
        """Whether ``key`` is one of this row's keys."""
        return any(fnmatch.fnmatchcase(key, p) for p in self.patterns)


# kind | keys | fate | neutral (listed rows: a Python literal) | why
_TABLE = r"""
main input | EDFile SeaStFile HydroFile MooringFile InflowFile ServoFile | read | | the module files semisub reads
main input | CompElast CompSeaSt CompHydro CompMooring CompAero CompInflow CompServo CompSub MHK | read | | module switches: the modules read, or refused naming what semisub cannot represent
main input | NRotors MirrorRotor | read | | one rotor (NRotors = 1 or refused); MirrorRotor checked as a flag (its sense has no effect on the fore-aft model)
main input | Gravity WtrDens WtrDpth MSL2SWL AirDens | read | | environment (the same as SeaState's, or refused)
main input | TMax | read | | required by the version check (a main file without it is not a v4/v5 deck)
main input | CompIce | listed | 0 | ice loads (IceFloe/IceDyn)
main input | CompSoil | listed | 0 | soil–structure interaction (SoilDyn, for fixed-bottom turbines)
main input | AeroFile | no effect | | AeroDyn's blade aerodynamics are not read: the rotor's thrust is the controller's performance table (ServoDyn's DISCON.IN, PerfFileName) at the operating point
main input | BDBldFile(*) SubFile IceFile SoilFile *_path | no effect | | files of modules semisub does not read (CompElast = 2's BeamDyn blades: their mass is ElastoDyn's blade file's) or openfast-io's folder bookkeeping
main input | DT ModCoupling InterpOrder NumCrctn DT_UJac UJacSclFact RhoInf ConvTol MaxConvIter | no effect | | OpenFAST's time integration and module coupling
main input | Linearize CalcSteady TrimCase TrimTol TrimGain Twr_Kdmp Bld_Kdmp NLinTimes LinTimes LinInputs LinOutputs LinOutJac LinOutMod | no effect | | OpenFAST's own linearisation (semisub linearises its own model)
main input | KinVisc Patm Pvap SpdSound | no effect | | viscosity, pressures and speed of sound: cavitation and aeroacoustics (the members' coefficients are given, not computed from Reynolds numbers)
main input | Echo AbortLevel SumPrint SttsTime ChkptTime DT_Out TStart OutFileFmt TabDelim OutFmt WrVTK VTK_type VTK_fields VTK_fps | no effect | | outputs and messages
ElastoDyn | BldFile? TwrFile | read | | the blade and tower files
ElastoDyn | NumBl BldNodes TwrNodes | read | | counts (checked); BldNodes the blades' integration, as ElastoDyn's
ElastoDyn | PtfmSgDOF PtfmSwDOF PtfmHvDOF PtfmRDOF PtfmPDOF PtfmYDOF | read | | the platform's DOFs: surge, heave and pitch kept when on; sway, roll and yaw listed when on
ElastoDyn | FlapDOF1 EdgeDOF DrTrDOF GenDOF YawDOF TeetDOF TwFADOF1 | read | | listed by the importer when they switch on what semisub does not model (TwFADOF1 when off)
ElastoDyn | FlapDOF2 | listed | False | the blades' second flap mode (semisub's blades are rigid, their mass at the hub)
ElastoDyn | PitchDOF | listed | False | the blades' pitch DOF
ElastoDyn | TwFADOF2 | listed | True | OpenFAST's tower without its second fore-aft mode (semisub's finite-element tower has every fore-aft mode)
ElastoDyn | TwSSDOF1 TwSSDOF2 | listed | False | the tower's side-to-side bending (semisub's tower bends fore-aft)
ElastoDyn | Furling | listed | False | rotor and tail furl
ElastoDyn | NacYaw | read | | listed when the nacelle is yawed off the wind
ElastoDyn | TipRad HubRad PreCone(*) OverHang ShftTilt Twr2Shft TowerHt TowerBsHt HubCM NacCMxn NacCMzn | read | | rotor and nacelle geometry
ElastoDyn | TipMass(*) HubMass HubIner NacMass NacYIner YawBrMass | read | | rotor–nacelle masses and inertias (the tip body)
ElastoDyn | PtfmMass PtfmCMxt PtfmCMyt PtfmCMzt PtfmRIner PtfmPIner PtfmYIner PtfmXYIner PtfmXZIner PtfmYZIner PtfmRefzt | read | | the platform's mass, centre of mass, inertias and reference point
ElastoDyn | PtfmRefxt PtfmRefyt | listed | 0.0 | a platform reference point off the tower's axis
ElastoDyn | NacCMyn | listed | 0.0 | a lateral offset of the nacelle's centre of mass (semisub's model is the fore-aft plane)
ElastoDyn | BlPIner(*) PBrIner(*) | no effect | | the blades' pitch inertia (no pitch DOF: PitchDOF is listed)
ElastoDyn | GBoxEff | read | | the gearbox's losses in the rotor's torque balance (rotor.gearbox_efficiency)
ElastoDyn | GBRatio GenIner DTTorSpr DTTorDmp | no effect | | the drivetrain's dynamics (the rotor's speed is not a DOF: GenDOF and DrTrDOF are listed; the gear ratio is DISCON.IN's WE_GearboxRatio)
ElastoDyn | TeetMod TeetDmpP TeetDmp TeetCDmp TeetSStP TeetHStP TeetSSSp TeetHSSp Delta3 UndSling HubIner_Teeter | no effect | | teeter (TeetDOF is read)
ElastoDyn | YawFrctMod M_CSmax M_FCSmax M_MCSmax M_CD M_FCD M_MCD sig_v sig_v2 OmgCut | no effect | | yaw-bearing friction (YawDOF is read)
ElastoDyn | FurlFile | no effect | | the furl file (Furling is listed)
ElastoDyn | RotSpeed BlPitch? OoPDefl IPDefl TeetDefl Azimuth TTDspFA TTDspSS PtfmSurge PtfmSway PtfmHeave PtfmRoll PtfmPitch PtfmYaw | no effect | | initial conditions of a time simulation (semisub's responses are stationary, about the mean offset from the loads; the rotor's speed and pitch are its controller's schedule's at the mean wind: [rotor])
ElastoDyn | AzimB1Up | no effect | | the azimuth's reference
ElastoDyn | Method DT TStart | no effect | | ElastoDyn's time integration and its start
ElastoDyn | Echo SumPrint OutFile TabDelim OutFmt DecFact NTwGages TwrGagNd NBlGages BldGagNd ShftGagL NcIMUxn NcIMUyn NcIMUzn BldNd_* | no effect | | outputs (the nacelle IMU is an output position; semisub's sensors are its own)
ElastoDyn tower | NTwInpSt HtFract TMassDen TwFAStif AdjTwMa AdjFASt | read | | the tower's distributed mass and fore-aft stiffness times their adjustment factors
ElastoDyn tower | TwrFADmp1 TwrFADmp2 | read | | the tower's structural damping
ElastoDyn tower | FAStTunr1 FAStTunr2 | listed | 1.0 | ElastoDyn's tuning of its fore-aft mode stiffnesses (semisub's tower uses TwFAStif as given)
ElastoDyn tower | TwFAM1Sh TwFAM2Sh | no effect | | ElastoDyn's assumed mode shapes (semisub's finite-element tower computes its own from TMassDen and TwFAStif)
ElastoDyn tower | TwSSStif AdjSSSt TwSSM1Sh TwSSM2Sh SSStTunr1 SSStTunr2 TwrSSDmp1 TwrSSDmp2 | no effect | | the side-to-side tower (TwSSDOF1/2 are listed)
ElastoDyn blade | NBlInpSt BlFract BMassDen AdjBlMs | read | | the blade's mass, integrated as ElastoDyn does
ElastoDyn blade | FlpStff EdgStff AdjFlSt AdjEdSt StrcTwst PitchAxis BldFlDmp? BldEdDmp1 FlStTunr? BldFl1Sh BldFl2Sh BldEdgSh | no effect | | blade flexibility (FlapDOF1/2 and EdgeDOF are listed)
SeaState | WaveHs WaveTp WavePkShp WaveMod | read | | the sea state as a JONSWAP (WavePkShp DEFAULT: the IEC 61400-3 rule); another WaveMod listed
SeaState | WaveDir WaveDirMod | read | | listed when the sea is not long-crested from ahead
SeaState | WvLowCOff WvHiCOff | read | | the first-order cut-offs, listed when they remove more than 1 % of the variance
SeaState | WtrDens WtrDpth MSL2SWL | read | | environment (the same as the main file's, or refused)
SeaState | CurrMod | read | | listed when the deck has a current (give [current])
SeaState | WaveStMod | listed | 0 | wave stretching to the instantaneous free surface (semisub's member kinematics stop at the still-water level)
SeaState | MCFD | listed | 0.0 | MacCamy–Fuchs diffraction on strip-theory members
SeaState | WvCrntMod | listed | 0 | wave–current interaction (Doppler shift and amplitude change)
SeaState | ConstWaveMod | listed | 0 | a constrained (design) wave
SeaState | CrestHmax CrestTime CrestXi CrestYi | no effect | | the constrained wave (ConstWaveMod is listed)
SeaState | WaveDirRange WaveDirSpread WaveNDir | no effect | | directional spreading (WaveDirMod is read)
SeaState | WvDiffQTF WvSumQTF WvLowCOffD WvHiCOffD WvLowCOffS WvHiCOffS | no effect | | second-order wave kinematics (HydroDyn's DiffQTF and SumQTF are read)
SeaState | CurrSSV0 CurrSSDir CurrNSRef CurrNSV0 CurrNSDir CurrDIV CurrDIDir | no effect | | the current (CurrMod is read)
SeaState | WaveSeed? WaveNDAmp WaveTMax WaveDT WvKinFile | no effect | | the realisation of OpenFAST's record (semisub draws its own: sweep.seed, sea.components)
SeaState | X_HalfWidth Y_HalfWidth Z_Depth NX NY NZ | no effect | | SeaState's kinematics grid
SeaState | Echo NWaveElev WaveElevxi WaveElevyi NWaveKin WaveKinxi WaveKinyi WaveKinzi SeaStSum OutSwtch OutFmt OutSFmt | no effect | | outputs
HydroDyn | PotMod PotFile WAMITULEN NBody ExctnMod RdtnMod | read | | the WAMIT body (one body; no excitation or radiation listed)
HydroDyn | PtfmVol0 PtfmCOBxt PtfmCOByt PtfmRefxt PtfmRefyt PtfmRefzt PtfmRefztRot | read | | displaced volume, centre of buoyancy and the body's reference point
HydroDyn | AddF0 AddCLin AddBLin AddBQuad | read | | added loads, stiffness and damping
HydroDyn | MnDrift NewmanApp DiffQTF SumQTF | read | | the mean drift file; full QTFs listed
HydroDyn | NMGDepths NFillGroups | read | | marine growth and filled members, listed
HydroDyn | NMembers MemberID MJointID? MPropSetID? MSecGeom MDivSize MCoefMod PropPot JointID Jointxi Jointyi Jointzi JointAxID CylPropSetID CylPropD AxCoefID AxCd | read | | the strip-theory members: ends, diameter, strip length, coefficient table, potential-flow flag, the joints' axial drag
HydroDyn | CylSimplCd CylSimplCa CylDpth CylDpthCd CylDpthCa MemberID_HydCCyl CylMemberCd? CylMemberCa? CylMemberAxCd? | read | | the members' drag and added-mass coefficients (simple, depth-based at mid-depth, member-based: the ends' mean, listed when they differ)
HydroDyn | Cyl*MG* | no effect | | coefficients with marine growth (NMGDepths is read)
HydroDyn | Rec* MemberID_HydCRec NCoefMembersRec NCoefDpthRec NPropSetsRec | no effect | | rectangular members (refused: MSecGeom = 2)
HydroDyn | CylSimplCp CylDpthCp CylMemberCp? AxCp CylSimplAxCp CylDpthAxCp CylMemberAxCp? | listed | 1.0 | the dynamic-pressure (Froude–Krylov) factor (semisub's strip theory takes 1)
HydroDyn | CylSimplCb CylDpthCb CylMemberCb? | listed | 1.0 | the buoyancy factor of strip-theory members
HydroDyn | CylSimplAxCd CylDpthAxCd | listed | 0.0 | the member-end axial drag of the simple and depth-based tables (semisub reads the joints' and the member-based table's)
HydroDyn | AxCa CylSimplAxCa CylDpthAxCa CylMemberAxCa? | listed | 0.0 | axial added mass at joints and member ends
HydroDyn | AxFDMod | listed | 0 | the axial drag's formulation
HydroDyn | AxVnCOff | listed | 0.0 | the axial drag's cut-off frequency
HydroDyn | AxFDLoFSc | listed | 1.0 | the axial drag's low-frequency scaling
HydroDyn | AMMod | listed | 0 | distributed added mass up to the instantaneous free surface
HydroDyn | HstMod | listed | 0 | strip-theory hydrostatics up to the instantaneous free surface (semisub's hydrostatics are linear, from the potential-flow data)
HydroDyn | MHstLMod | listed | 1 | the strip-theory members' hydrostatic load model
HydroDyn | ExctnDisp | listed | 0 | wave excitation at the displaced position
HydroDyn | WaveDisp | listed | 0 | wave kinematics at the displaced position
HydroDyn | PtfmYMod | listed | 0 | large platform yaw
HydroDyn | PtfmRefY | listed | 0.0 | a platform yaw offset
HydroDyn | NAddDOF | listed | 0 | generalised DOFs of the WAMIT body
HydroDyn | PtfmYCutOff ExctnCutOff NExctnHdg | no effect | | filters and headings of the displaced-position models (ExctnDisp, PtfmYMod listed)
HydroDyn | RdtnTMax RdtnDT | no effect | | the radiation kernel's length and step (semisub fits its own radiation memory to WAMIT's damping)
HydroDyn | NBodyMod | no effect | | the coupling of several WAMIT bodies (NBody is read: one body)
HydroDyn | NJoints NPropSetsCyl NCoefMembersCyl NCoefDpthCyl NAxCoef | no effect | | the tables' counts (each table's rows are checked against its count)
HydroDyn | CylPropThck JointOvrlp MSpinOrient | no effect | | wall thickness (of filled members: NFillGroups is read), joint overlap (HydroDyn's only option), a rectangular member's spin
HydroDyn | FillNumM FillMList FillFSLoc FillDens MGDpth MGThck MGDens | no effect | | filled members and marine growth (NFillGroups, NMGDepths are read)
HydroDyn | Echo HDSum OutAll OutSwtch OutFmt OutSFmt NMOutputs NJOutputs MemberID_out NOutLoc NodeLocs JOutLst | no effect | | outputs
MoorDyn | Name Diam MassDen EA NonLinearEA Point_ID Attachment X Y Z Line_ID LineType AttachA AttachB UnstrLen option_names | read | | line types, points and lines as MoorPy's catenaries; options setting depth, density or gravity apart from the main file refused
MoorDyn | Ca CaAx Cd CdAx | listed | 0.0 | the lines' hydrodynamic added mass and drag (MoorPy's lines are quasi-static)
MoorDyn | EI | listed | 0.0 | the lines' bending stiffness
MoorDyn | Body_ID Rod_ID Rod_Name | listed | [] | MoorDyn bodies and rods
MoorDyn | M V CA CdA | no effect | | point masses, volumes and coefficients: they act on free points only, which semisub refuses
MoorDyn | BA_zeta NumSegs Cl dF cF option_values option_descriptions | no effect | | the lines' internal damping, discretisation and MoorDyn's solver options (a water depth, density or gravity among them is refused)
MoorDyn | Outputs | no effect | | outputs
InflowWind | WindType HWindSpeed RefHt PLExp PropagationDir VFlowAng | read | | the steady wind (another WindType listed; VFlowAng listed)
InflowWind | FileName_Uni RefHt_Uni RefLength FileName_BTS FileNameRoot TowerFile FileName_u FileName_v FileName_w nx ny nz dx dy dz RefHt_Hawc ScaleMethod SFx SFy SFz SigmaFx SigmaFy SigmaFz URef WindProfile PLExp_Hawc Z0 XOffset VelInterpCubic | no effect | | wind files (WindType is read: a file-based wind is listed)
InflowWind | SensorType NumPulseGate PulseSpacing NumBeam FocalDistanceX FocalDistanceY FocalDistanceZ RotorApexOffsetPos URefLid MeasurementInterval LidRadialVel ConsiderHubMotion | no effect | | the lidar's simulation
InflowWind | Echo SumPrint NWindVel WindVxiList WindVyiList WindVziList | no effect | | outputs
ServoDyn | PCMode VSContrl DLL_InFile | read | | the controller's switches (checked) and its DISCON.IN: rotor.controller, the operating point from its schedule and performance table
ServoDyn | NumBStC NumNStC NumTStC NumSStC | listed | 0 | the deck's structural controls (StC: tuned mass dampers): give them as [[dampers]]
ServoDyn | BStCfiles NStCfiles TStCfiles SStCfiles | no effect | | the structural controls' files (their counts are listed)
ServoDyn | AfCmode CCmode | listed | 0 | active aerodynamic flaps and cable control
ServoDyn | AfC_Mean AfC_Amp AfC_Phase | no effect | | the flaps' command (AfCmode is listed)
ServoDyn | Ptch_Cntrl Ptch_SetPnt Ptch_Min Ptch_Max PtchRate_Min PtchRate_Max TPCOn TPitManS* PitManRat(*) BlPitchF(*) PitSpr(*) PitDamp(*) PitNeut(*) | no effect | | pitch control and manoeuvres (the blade pitch is held at the operating point; PCMode is read)
ServoDyn | VS_RtGnSp VS_RtTq VS_Rgn2K VS_SlPc GenModel GenEff GenTiStr GenTiStp SpdGenOn TimGenOn TimGenOf TEC_* SIG_* | no effect | | the generator and its torque control (the rotor's speed is not a DOF: GenDOF is listed)
ServoDyn | HSSBrMode THSSBrDp HSSBrDT HSSBrTqF | no effect | | the shaft brake (events of a time simulation)
ServoDyn | YCMode TYCOn YawNeut YawSpr YawDamp TYawManS YawManRat NacYawF NacYaw_North | no effect | | yaw control (YawDOF is read)
ServoDyn | DLL_FileName DLL_ProcName DLL_DT DLL_Ramp BPCutoff DLL_NumTrq GenSpd_TLU GenTrq_TLU Gain_OM GenSpd_MinOM GenSpd_MaxOM GenSpd_Dem GenTrq_Dem GenPwr_Dem | no effect | | the controller library's interface (its DISCON.IN is read)
ServoDyn | Echo DT TStart SumPrint OutFile TabDelim OutFmt | no effect | | time step and outputs
"""


def _rows(text: str) -> tuple[KeyRow, ...]:
    out = []
    for n, line in enumerate(text.strip().splitlines(), 1):
        parts = [p.strip() for p in line.split("|")]
        if len(parts) != 5 or parts[2] not in FATES:
            raise ValueError(f"semisub.deck_keys table row {n}: {line!r} is not 'kind | keys | fate | neutral | why'")
        kind, keys, fate, neutral, why = parts
        if (fate == "listed") != (neutral != ""):
            raise ValueError(f"semisub.deck_keys table row {n}: a listed row needs its neutral value, others none")
        out.append(KeyRow(kind, tuple(keys.split()), fate, why, ast.literal_eval(neutral) if neutral else None))
    return tuple(out)


ROWS: tuple[KeyRow, ...] = _rows(_TABLE)
KINDS: tuple[str, ...] = tuple(dict.fromkeys(r.kind for r in ROWS))


def row_for(kind: str, key: str) -> KeyRow | None:
    """The table's row for ``key`` of a ``kind`` file; None where the table does not know it."""
    hits = [r for r in ROWS if r.kind == kind and r.matches(key)]
    return hits[0] if hits else None


def _same(value: Any, neutral: Any) -> bool:
    """Whether one of a key's values is the neutral one (numbers as numbers, words case-blind)."""
    if isinstance(neutral, bool) or isinstance(value, bool):
        word = str(value).strip().strip('"').lower()
        return word in (("true", "t") if neutral else ("false", "f"))
    if isinstance(neutral, (int, float)):
        try:
            return math.isclose(float(value), float(neutral), rel_tol=0, abs_tol=1e-12)
        except (TypeError, ValueError):
            return False
    return str(value).strip().strip('"').lower() == str(neutral).lower()


def is_neutral(value: Any, neutral: Any) -> bool:
    """Whether a key's value (a scalar, or a list of them: a table's column, a per-blade value)
    makes leaving it out exact: every element the neutral value; an empty column is neutral."""
    if isinstance(neutral, list):
        return value is None or (hasattr(value, "__len__") and not isinstance(value, str) and len(value) == 0)
    if hasattr(value, "tolist"):
        value = value.tolist()
    if isinstance(value, (list, tuple)):
        return all(is_neutral(v, neutral) for v in value)
    return _same(value, neutral)


def _shown(value: Any) -> str:
    if hasattr(value, "tolist"):
        value = value.tolist()
    if isinstance(value, (list, tuple)):
        items = sorted({str(v) for v in value}, key=str)
        return "[" + ", ".join(items[:4]) + (", …" if len(items) > 4 else "") + "]"
    return str(value)


def unmodelled(kind: str, name: str, values: dict[str, Any], skip: Iterable[str] = ()) -> list[str]:
    """One line per key of a ``kind`` file (named ``name``) that semisub leaves out and whose value
    is not the neutral one, and per key the table does not know; ``skip``: keys another reading
    already listed."""
    out, skip = [], set(skip)
    for key, value in values.items():
        if key in skip:
            continue
        row = row_for(kind, key)
        if row is None:
            out.append(f"{name}: {key} = {_shown(value)} is not read (semisub's table of {kind} keys does not know it)")
        elif row.fate == "listed" and not is_neutral(value, row.neutral):
            out.append(f"{name}: {key} = {_shown(value)} — {row.why}; left out (exact at {_shown(row.neutral)})")
    return out


def markdown() -> str:
    """The table as docs/openfast-keys.md."""
    lines = ["# OpenFAST deck keys and what semisub's import does with each", "",
             "Generated from `semisub.deck_keys` (`python -m semisub.deck_keys > docs/openfast-keys.md`); "
             "a test checks that it is current.", "",
             "* **read**: the importer reads it (a configuration value, a check, or its own message when it "
             "holds what semisub does not model);",
             "* **listed**: not modelled; listed as left out whenever the deck's value differs from the "
             "*exact at* value (the one that makes leaving it out exact);",
             "* **no effect**: cannot change what semisub computes (outputs, OpenFAST's own integration, "
             "initial conditions, settings of a module whose switch is read, data taken from another key).",
             "",
             "A key a file holds that is not in this table is listed as not read.  ServoDyn's DISCON.IN: "
             "its steady schedule is read as `[rotor] controller` (`semisub.turbine.rosco`: "
             "VS_ControlMode, VS_ConstPower, VS_TSRopt or VS_Rgn2K, PC_RefSpd, VS_RefSpd, VS_MinOMSpd, VS_RtTq or "
             "VS_RtPwr with VS_GenEff, WE_GearboxRatio, PC_MinPit, PC_MaxPit, PC_FinePit, PC_ControlMode, PS_Mode "
             "with PS_WindSpeeds and PS_BldPitchMin, WE_BladeRadius against TipRad, and PerfFileName's "
             "Cp/Ct/Cq table); its gains and filters are not yet read (issue 42).",
             ""]
    for kind in KINDS:
        lines += [f"## {kind}", "", "| keys | fate | exact at | why |", "|---|---|---|---|"]
        for r in ROWS:
            if r.kind == kind:
                keys = " ".join(f"`{p}`" for p in r.patterns)
                exact = "" if r.neutral is None else f"`{_shown(r.neutral)}`"
                lines.append(f"| {keys} | {r.fate} | {exact} | {r.why} |")
        lines.append("")
    return "\n".join(lines)


if __name__ == "__main__":
    print(markdown())
