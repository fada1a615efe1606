openapi: 3.0.3
info:
  title: phenorigd API
  version: "1"
  description: >
    The rig daemon's HTTP JSON API. Bound to 127.0.0.1 by default; bound elsewhere, every
    request needs "Authorization: Bearer <token>". Errors are {"error": "..."} (one printable
    line) with a 4xx or 5xx status: 400 for a malformed body, id or field, 404 for what does not
    exist, 409 for what the rig refuses now (a scan holds it, a fault is latched), 503 for a
    controller or camera that does not answer, 413 for a body over 1 MiB (a CSV import over 16 MiB),
    408 for a request whose header did not arrive within 10 s, 503 when too many connections are
    open. A plant id is 1-64 of A-Z a-z 0-9 . _ - (not starting with '.'); a barcode at most 64
    printable ASCII characters; the other fields at most 256 bytes of UTF-8 without control
    characters. The dashboard's files are served at / (no token needed: they hold no data).
servers:
  - url: http://127.0.0.1:8750
components:
  securitySchemes:
    bearer: {type: http, scheme: bearer}
  schemas:
    Error:
      type: object
      properties: {error: {type: string}}
    Plant:
      type: object
      required: [id]
      properties:
        id: {type: string}
        barcode: {type: string}
        genotype: {type: string}
        treatment: {type: string}
        pot: {type: string}
        sowing_date: {type: string, example: "2026-11-02"}
        stage: {type: string, example: V3}
        group: {type: string, example: drought-2027, description: trial group; schedules can name it}
        species: {type: string, enum: ["", soybean, cotton, wheat, maize, sorghum, generic], description: "its organs' species and thermal time's base; empty: the rig file's [plant] species"}
    Schedule:
      type: object
      description: A weekly slot (weekly + at) or a one-off (once), for plants, groups, or both.
      properties:
        id: {type: integer, readOnly: true}
        name: {type: string}
        plants: {type: array, items: {type: string}}
        groups: {type: array, items: {type: string}, description: resolved to their members when each slot comes due}
        weekly: {type: string, enum: [sun, mon, tue, wed, thu, fri, sat]}
        at: {type: string, example: "09:00", description: local time of day}
        once: {type: string, example: "2027-01-04T09:00", description: local time}
        checked_utc: {type: string, readOnly: true}
    Scan:
      type: object
      properties:
        id: {type: integer}
        plant: {type: string}
        stage: {type: string}
        state: {type: string, enum: [queued, waiting, homing, acquiring, verifying, stored, failed, cancelled]}
        reason: {type: string}
        folder: {type: string, description: relative to the data folder}
        images_planned: {type: integer}
        images_taken: {type: integer}
        created_utc: {type: string}
        updated_utc: {type: string}
        traits: {type: object, additionalProperties: {type: number}, description: the latest measurement's}
        uncertainty:
          type: object
          description: "The latest measurement's uncertainty per trait (traits stored without one are absent): sd, one standard deviation in the trait's unit, and source: repeatability (the rig's standard error of measurement from plants scanned several times on one day, as known when the value was stored) or bootstrap (the job's parametric bootstrap of its own cloud: its scale's disagreement with the reference object and its surface noise)."
          additionalProperties: {type: object, properties: {sd: {type: number}, source: {type: string, enum: [repeatability, bootstrap]}}}
        measurements:
          type: array
          description: Every measurement of the scan, oldest first, with where it came from.
          items:
            type: object
            properties:
              id: {type: integer}
              job: {type: integer, description: "the job that measured it (0: from before measurements kept their provenance)"}
              program_version: {type: string}
              created_utc: {type: string}
              options: {description: "the job's specification: its commands with every reconstruction and trait option"}
              calibration: {description: "the camera calibration the scan was taken with: {path, hash, rms_px}, or a sentence (none: the rig file's nominal camera; unknown for older scans)"}
        jobs: {type: array, items: {$ref: "#/components/schemas/Job"}}
        recon: {type: object, description: the reconstruction's recon.json}
        quality:
          type: object
          description: How far the reconstruction can be trusted (from recon.json).
          properties:
            images_registered: {type: integer}
            images_total: {type: integer}
            reference_disagreement: {type: number, description: the reference object against the calibration, as a fraction}
            reprojection_error_px: {type: number}
            silhouette_coverage: {type: number, description: share of the frames' plant pixels the cloud explains}
            outside_share: {type: number, description: share of the cloud's projections off the plant silhouettes}
            suspect: {type: boolean}
            suspect_reason: {type: string}
            warnings: {type: array, items: {type: string}}
    Job:
      type: object
      properties:
        id: {type: integer}
        kind: {type: string}
        scan: {type: integer}
        state: {type: string, enum: [queued, running, done, failed]}
        attempts: {type: integer}
        error: {type: string}
        backend: {type: string, enum: [local, slurm], description: where it was last submitted}
        backend_id: {type: string, description: the backend's id for it (a process id, a Slurm job id)}
        reason: {type: string, description: the backend's last word on it}
security:
  - bearer: []
paths:
  /api/status:
    get:
      summary: The rig, the scan in progress (with its progress), the job queue.
      responses: {"200": {description: status}}
  /api/plants:
    get:
      summary: Registered plants.
      responses: {"200": {description: plants, content: {application/json: {schema: {type: array, items: {$ref: "#/components/schemas/Plant"}}}}}}
    post:
      summary: Register a plant.
      requestBody: {content: {application/json: {schema: {$ref: "#/components/schemas/Plant"}}}}
      responses:
        "201": {description: registered}
        "400": {description: malformed, or already registered, content: {application/json: {schema: {$ref: "#/components/schemas/Error"}}}}
  /api/plants/{id}:
    patch:
      summary: Edit a plant; the fields the body names change, the others keep their values (its id cannot change).
      parameters: [{name: id, in: path, required: true, schema: {type: string}}]
      requestBody: {content: {application/json: {schema: {$ref: "#/components/schemas/Plant"}}}}
      responses:
        "200": {description: the plant as it now is}
        "400": {description: "a bad field, an id change, or a barcode another plant has", content: {application/json: {schema: {$ref: "#/components/schemas/Error"}}}}
        "404": {description: no such plant}
  /api/plants/import:
    post:
      summary: Register plants from CSV (header id,barcode,genotype,treatment,pot,sowing_date,stage,group); all or none.
      requestBody: {content: {text/csv: {schema: {type: string}}}}
      responses:
        "201": {description: "{imported: N}"}
        "400": {description: the first bad line, named}
  /api/scans:
    get:
      summary: Scans, optionally of one plant.
      parameters: [{name: plant, in: query, schema: {type: string}}]
      responses: {"200": {description: scans}}
    post:
      summary: Scan the plant that is on the table now.
      requestBody: {content: {application/json: {schema: {type: object, required: [plant], properties: {plant: {type: string}, stage: {type: string}}}}}}
      responses:
        "202": {description: "queued: {id, state}"}
        "400": {description: malformed}
        "404": {description: unknown plant}
  /api/scans/{id}:
    get:
      summary: One scan with its jobs, traits and recon.json.
      parameters: [{name: id, in: path, required: true, schema: {type: integer}}]
      responses:
        "200": {description: scan, content: {application/json: {schema: {$ref: "#/components/schemas/Scan"}}}}
        "404": {description: no such scan}
  /api/scans/{id}/cancel:
    post:
      summary: Cancel a queued scan, or stop the turn of the running one (frames taken are kept).
      parameters: [{name: id, in: path, required: true, schema: {type: integer}}]
      responses: {"202": {description: cancelling}, "404": {description: no such scan}, "409": {description: already finished}}
  /api/scans/{id}/frames:
    get:
      summary: "A scan's frames in angle order: name, index, angle_deg, reshot (from scan.json once stored; while it is made, the names on disk so far)."
      parameters: [{name: id, in: path, required: true, schema: {type: integer}}]
      responses: {"200": {description: "{scan, frames}"}, "404": {description: no such scan, or no frames yet}}
  /api/scans/{id}/frames/{name}:
    get:
      summary: One frame of a scan (PNG as stored), or with width a JPEG thumbnail that wide (the aspect kept); names are file names in its images/ folder.
      parameters:
        - {name: id, in: path, required: true, schema: {type: integer}}
        - {name: name, in: path, required: true, schema: {type: string}}
        - {name: width, in: query, schema: {type: integer, minimum: 1, maximum: 2048}}
      responses: {"200": {description: image/png or image/jpeg}, "400": {description: not a file name, or a bad width}, "404": {description: no such frame}}
  /api/scans/{id}/cloud:
    get:
      summary: "The latest measurement's cloud for a viewer: organs.ply where organs were measured (with its organ and instance labels), else plant.ply, thinned on the server to at most max_points of its own points (one per voxel of the smallest voxel size that leaves no more). Binary PLY; the headers X-Phenorig-Source (the file), X-Phenorig-Points (served of total) and X-Phenorig-Voxel-M (0 when nothing was thinned)."
      parameters:
        - {name: id, in: path, required: true, schema: {type: integer}}
        - {name: max_points, in: query, schema: {type: integer, minimum: 1, maximum: 5000000, default: 200000}}
      responses: {"200": {description: application/octet-stream}, "400": {description: a bad max_points}, "404": {description: no measured cloud yet}}
  /api/scans/{id}/organs:
    get:
      summary: "The organs of a scan's latest measurement (a rig file with [plant] species): each with organ (leaf, stem), instance (its id in organs.ply) and traits (organs.json's keys: length_m, width_m, area_m2, mesh_area_m2, angle_deg, insertion_height_m, azimuth_deg, rank; height_m, base_diameter_m), where stored uncertainty (one SD per trait, in its unit) and uncertainty_source (per trait: bootstrap or repeatability), and cloud, the labelled cloud's address."
      parameters: [{name: id, in: path, required: true, schema: {type: integer}}]
      responses: {"200": {description: "{scan, organs, cloud}"}, "404": {description: no such scan, or it has no organs}}
  /api/scans/{id}/organs.ply:
    get:
      summary: "The labelled cloud of the scan's latest measurement: binary PLY with integer organ (2 stem, 3 petiole, 4 leaf, 7 other) and instance fields."
      parameters: [{name: id, in: path, required: true, schema: {type: integer}}]
      responses: {"200": {description: application/octet-stream}, "404": {description: no labelled cloud}}
  /api/rig:
    get:
      summary: "The rig's hardware: controller (reachable, state, fault, fault_action, homed, angle_deg, speed_rpm, firmware, or reachable false with error), camera (present, driver, id, vendor, model, serial, or error; opened at most every 10 s), scan (the one in progress, or null). While a scan or an operation holds the rig, the last probe's figures with busy saying what holds it."
      responses: {"200": {description: the rig}}
  /api/rig/home:
    post:
      summary: Home the table; answers once it rests at zero (the controller gives up after its homing timeout, HR HOMING_TIMEOUT_S).
      responses:
        "200": {description: "{controller}: its state after"}
        "409": {description: "a scan holds the rig, or the controller refuses (a latched fault, the e-stop)", content: {application/json: {schema: {$ref: "#/components/schemas/Error"}}}}
        "503": {description: the controller does not answer}
  /api/rig/clear-fault:
    post:
      summary: Clear the controller's latched faults (refused while the e-stop is pressed).
      responses: {"200": {description: "{controller}: its state after"}, "409": {description: a scan holds the rig, or the controller refuses}, "503": {description: the controller does not answer}}
  /api/jobs:
    get:
      summary: "The job queue (reconstruction and traits after each stored scan, and re-runs): each with id, kind, scan, state (queued, running, done, failed), attempts, error, backend (local or slurm), backend_id (the Slurm job id) and reason (the backend's last word)."
      responses: {"200": {description: jobs}}
  /api/reprocess:
    post:
      summary: "Reconstruct and measure stored scans again, one job each; every filter given must hold. Each job writes to reprocess-JOB/ in its scan's folder and stores its traits as a new measurement beside the earlier ones."
      requestBody:
        content:
          application/json:
            schema:
              type: object
              properties:
                scans: {type: array, items: {type: integer}}
                since: {type: string, description: "ISO 8601 UTC date or time: scans taken then or later"}
                plants: {type: array, items: {type: string}}
                genotype: {type: string}
                options: {type: object, description: "phenorig recon options to change, named as its flags without dashes (voxel_mm: 1.5, photo_consistency: false)"}
                resources: {type: object, description: "cpus, memory_mb, time_limit_min, partition, account: what each job asks the cluster for"}
                backend: {type: string, enum: [local, slurm], description: "default: the rig file's [jobs] backend"}
      responses:
        "202": {description: "{jobs: [{job, scan}], count, backend}"}
        "400": {description: "an unknown or out-of-range option, named (as phenorig recon says it)", content: {application/json: {schema: {$ref: "#/components/schemas/Error"}}}}
        "404": {description: no stored scan matches}
  /api/traits:
    get:
      summary: "Stored traits, one row per scan and trait: scan, plant, genotype, date_utc, trait, value, unit, uncertainty (one standard deviation in the unit; null where none was stored), uncertainty_source (repeatability or bootstrap). CSV columns in that order, with measurement before uncertainty when measurements=all."
      parameters:
        - {name: plant, in: query, schema: {type: string}}
        - {name: genotype, in: query, schema: {type: string}}
        - {name: from, in: query, schema: {type: string}, description: ISO 8601 UTC}
        - {name: to, in: query, schema: {type: string}}
        - {name: format, in: query, schema: {type: string, enum: [json, csv]}}
        - {name: measurements, in: query, schema: {type: string, enum: [latest, all]}, description: "latest (default): each scan's latest measurement; all: every one, with a measurement key (a measurement column in CSV)"}
      responses: {"200": {description: rows}}
  /api/organs:
    get:
      summary: "Stored organ traits, one row per scan, organ and trait (each scan's latest measurement): scan, plant, genotype, date_utc, organ, instance, trait, value, unit."
      parameters:
        - {name: plant, in: query, schema: {type: string}}
        - {name: genotype, in: query, schema: {type: string}}
        - {name: from, in: query, schema: {type: string}, description: ISO 8601 UTC}
        - {name: to, in: query, schema: {type: string}}
        - {name: format, in: query, schema: {type: string, enum: [json, csv]}}
      responses: {"200": {description: rows}}
  /api/growth:
    get:
      summary: "A trait's growth curve over the stored scans, for one plant or one genotype (its plants' points pooled, each plant's own curve, and the spread of their parameters); x is days after the registry's sowing date (or after the first scan, noted) or thermal time (each scan's degree-days since sowing, hourly method, where the climate log covers it without a gap). Keys: trait, x, model, n, parameters {name: {estimate, std_error, ci_low, ci_high}}, inflection_x, inflection_y, max_rate, phases [{phase, from, to, increment}], rmse, r2, points [{plant, x, y}], notes; a series too short to fit keeps its points and says why under error."
      parameters:
        - {name: trait, in: query, required: true, schema: {type: string}}
        - {name: plant, in: query, schema: {type: string}}
        - {name: genotype, in: query, schema: {type: string}}
        - {name: x, in: query, schema: {type: string, enum: [days, gdd]}}
        - {name: model, in: query, schema: {type: string, enum: [logistic, gompertz, richards]}}
      responses:
        "200": {description: the curve}
        "400": {description: "no trait, neither or both of plant and genotype, an unknown x or model", content: {application/json: {schema: {$ref: "#/components/schemas/Error"}}}}
        "404": {description: "no value of the trait for that plant or genotype", content: {application/json: {schema: {$ref: "#/components/schemas/Error"}}}}
  /api/temperature:
    get:
      summary: "The climate log, oldest first: the controller's air sensor sampled every climate.sample_interval_s (status ok, absent, fault or unreachable) and imported weather loggers (source: the file). Keys: time_utc, temperature_c, humidity_pct (null where none), status, source."
      parameters:
        - {name: from, in: query, schema: {type: string}, description: ISO 8601 UTC}
        - {name: to, in: query, schema: {type: string}}
        - {name: format, in: query, schema: {type: string, enum: [json, csv]}}
      responses: {"200": {description: samples}}
  /api/temperature/sample:
    post:
      summary: Read the controller's air sensor now and store the sample.
      responses: {"201": {description: "{time_utc, status, temperature_c, humidity_pct}"}}
  /api/temperature/import:
    post:
      summary: "A weather logger's CSV as the body (a time column: time_utc, time, timestamp, datetime or date_time; a temperature column: temperature_c, temperature, temp_c or air_temperature_c; humidity optional); an empty temperature cell is a missed sample."
      parameters:
        - {name: name, in: query, schema: {type: string}, description: the file's name, for messages and the samples' source}
        - {name: utc_offset_h, in: query, schema: {type: number}, description: its times are local, this far ahead of UTC}
      requestBody: {content: {text/csv: {schema: {type: string}}}}
      responses:
        "201": {description: "{imported, from_utc, to_utc}"}
        "400": {description: "a bad time or temperature, named by its line", content: {application/json: {schema: {$ref: "#/components/schemas/Error"}}}}
        "413": {description: the upload is too large}
  /api/phyllochron:
    get:
      summary: "A plant's phyllochron: the inverse slope of its stored Haun stage (the organ step) on each scan's thermal time since sowing, in degree-days per leaf with its delta-method standard error, and each main-stem leaf's elongation rate between consecutive scans by rank. Keys: plant, n, phyllochron_cd_per_leaf, std_error, slope_leaves_per_cd, r2, points [{scan, gdd, haun_stage}], leaf_elongation [{rank, from_gdd, to_gdd, rate_mm_per_cd}]."
      parameters: [{name: plant, in: query, required: true, schema: {type: string}}]
      responses:
        "200": {description: the phyllochron}
        "404": {description: "fewer than 3 scans with both a Haun stage and thermal time, or a Haun stage that does not rise", content: {application/json: {schema: {$ref: "#/components/schemas/Error"}}}}
  /api/models/stepwise:
    post:
      summary: "Stepwise regression on the stored traits (one row per scan, with its stage), joined with a table sent as the body (CSV, e.g. yields per plant, joined on the plant's id), as `phenorig model stepwise` gives it: response, n, selected, coefficients {name: {estimate, std_error, t, p}}, vif, r2, adj_r2, rmse, mae, aic, loocv {r2, rmse, rrmse, ase, mpse}, steps, predictions, notes."
      parameters:
        - {name: response, in: query, required: true, schema: {type: string}}
        - {name: stage, in: query, schema: {type: string}}
        - {name: method, in: query, schema: {type: string, enum: [forward, backward, both]}}
        - {name: criterion, in: query, schema: {type: string, enum: [p, aic]}}
        - {name: enter, in: query, schema: {type: number}}
        - {name: remove, in: query, schema: {type: number}}
        - {name: predictors, in: query, schema: {type: string}, description: comma separated}
        - {name: format, in: query, schema: {type: string, enum: [json, csv]}}
      requestBody: {content: {text/csv: {schema: {type: string}}}}
      responses:
        "200": {description: the model}
        "400": {description: a bad parameter or table}
        "422": {description: "the model cannot be fitted (a constant or missing response, too few rows, more predictors than plants)", content: {application/json: {schema: {$ref: "#/components/schemas/Error"}}}}
  /api/models/fit:
    post:
      summary: "One response on one trait in the linear, power, exponential, poly2 and log forms with leave-one-out metrics, per group on request, as `phenorig model fit` gives it; the body as for stepwise."
      parameters:
        - {name: x, in: query, required: true, schema: {type: string}}
        - {name: y, in: query, required: true, schema: {type: string}}
        - {name: form, in: query, schema: {type: string, enum: [linear, power, exponential, poly2, log, all]}}
        - {name: group, in: query, schema: {type: string}}
        - {name: stage, in: query, schema: {type: string}}
        - {name: outlier_threshold, in: query, schema: {type: number}}
        - {name: format, in: query, schema: {type: string, enum: [json, csv]}}
      requestBody: {content: {text/csv: {schema: {type: string}}}}
      responses: {"200": {description: the fits}, "422": {description: cannot be fitted}}
  /api/repeatability:
    get:
      summary: "Each trait's repeatability from the plants scanned several times on one day: ICC(2,1) (two-way random, absolute agreement, Shrout and Fleiss 1979) with its 95 % interval, the within-plant CV, the SEM and the smallest detectable change. Keys per trait: plants, repeats, icc, ci_low, ci_high, cv, sem, sdc (or error)."
      parameters:
        - {name: trait, in: query, schema: {type: string}, description: "one or more, comma separated (default: every trait)"}
        - {name: plants, in: query, schema: {type: string}, description: "comma separated (default: every plant)"}
      responses: {"200": {description: "{trait: repeatability}"}, "404": {description: an unknown trait}}
  /api/drift:
    get:
      summary: "The rig's own figures scan by scan from each stored scan's recon.json: the reference object's disagreement with the calibration's scale (|scale - 1|) and COLMAP's reprojection error, with warnings when the last 5 scans drift beyond [quality] max_reference_disagreement (0.02) or the reprojection error rises by more than max_reprojection_rise_px (0.5) over the first 5 scans'; the status carries the same warnings (over the last 20 scans). Keys: scans [{scan, plant, created_utc, reference_disagreement, reprojection_error_px}], warnings."
      parameters: [{name: last, in: query, schema: {type: integer}, description: the last N stored scans (default all)}]
      responses: {"200": {description: the figures and warnings}}
  /api/thermal-time:
    get:
      summary: "A plant's growing degree days since its sowing date (the site's midnight, climate.utc_offset_h) with the rig's base temperature (plant.base_temperature_c, by species by default), by the daily mean method and by integration of the log; gaps (three missed samples at the log's pace, or half an hour) are listed, never bridged. Keys: plant, sowing_date, to_utc, base_temperature_c, gdd_daily_mean, gdd_hourly, complete, gaps [{from_utc, to_utc}], days [{date, t_min_c, t_max_c, daily_mean_gdd, hourly_gdd, complete}]."
      parameters:
        - {name: plant, in: query, required: true, schema: {type: string}}
        - {name: to, in: query, schema: {type: string}, description: ISO 8601 UTC (default now)}
      responses:
        "200": {description: the thermal time}
        "404": {description: no such plant}
        "409": {description: the plant has no sowing date}
  /api/schedules:
    get:
      summary: The schedules.
      responses: {"200": {description: schedules, content: {application/json: {schema: {type: array, items: {$ref: "#/components/schemas/Schedule"}}}}}}
    post:
      summary: Add a schedule; each slot that comes due makes a waiting scan per plant.
      requestBody: {content: {application/json: {schema: {$ref: "#/components/schemas/Schedule"}}}}
      responses:
        "201": {description: "{id}"}
        "400": {description: "malformed, an unknown plant, an empty group, or a bad time", content: {application/json: {schema: {$ref: "#/components/schemas/Error"}}}}
  /api/schedules/{id}:
    delete:
      summary: Remove a schedule (scans it already made stay).
      parameters: [{name: id, in: path, required: true, schema: {type: integer}}]
      responses: {"200": {description: removed}, "404": {description: no such schedule}}
  /api/barcode:
    post:
      summary: A barcode was read (the plant is on the table); serves its waiting scan or starts one.
      requestBody: {content: {application/json: {schema: {type: object, required: [code], properties: {code: {type: string}}}}}}
      responses: {"202": {description: "{id, state}"}, "404": {description: unknown barcode}}
  /api/events:
    get:
      summary: Server-Sent Events, one JSON object per event (scan states, turn progress, jobs).
      responses: {"200": {description: text/event-stream}}
