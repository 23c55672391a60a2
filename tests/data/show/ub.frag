// Undefined behaviour that stays finite, each kind in some fragments only.
varying vec4 point_position;
varying vec3 normal_vector;
uniform vec3 light_position;

void main()
{
    vec3 N = normalize( normal_vector );
    vec3 L = normalize( light_position - point_position.xyz );
    float dd = dot( N, L );
    float band = clamp( 0.5, dd, 0.25 );
    float weights[3];
    weights[0] = 0.25;
    weights[1] = 0.5;
    weights[2] = 0.75;
    float sum = 0.0;
    for ( int i = 0; i < 4; i++ ) {
        if ( i < 3 || dd < -0.5 ) sum += weights[i];
    }
    gl_FragColor = vec4( band, sum, 0.0, 1.0 );
}
